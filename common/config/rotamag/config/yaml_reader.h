#pragma once
// Validated accessors over yaml-cpp nodes for the configuration files (coils.yaml, drive.yaml, ...). Every
// failure throws ConfigError naming the file, the line, the key path and the reason.
#include <yaml-cpp/yaml.h>

#include <array>
#include <initializer_list>
#include <string>
#include <type_traits>

#include "rotamag/config/coil_config.h"
#include "rotamag/util/types.h"

namespace rotamag {

class YamlReader {
 public:
  explicit YamlReader(std::string source) : source_(std::move(source)) {}
  const std::string& source() const { return source_; }

  [[noreturn]] void fail(const YAML::Node& at, const std::string& key, const std::string& why) const;
  // Unknown keys are errors (a misspelt limit must not silently keep its default).
  void onlyKeys(const YAML::Node& map, const std::string& ctx, std::initializer_list<const char*> allowed) const;
  YAML::Node require(const YAML::Node& map, const std::string& ctx, const char* key) const;

  double number(const YAML::Node& n, const std::string& key) const;   // finite
  int integer(const YAML::Node& n, const std::string& key) const;
  double positive(const YAML::Node& map, const std::string& ctx, const char* key) const;  // required, > 0
  Vec3 vec3(const YAML::Node& n, const std::string& key) const;

  // Optional keys: `out` keeps its default when the key is absent or null.
  void optNumber(const YAML::Node& map, const std::string& ctx, const char* key, double& out) const;
  void optInt(const YAML::Node& map, const std::string& ctx, const char* key, int& out) const;
  void optBool(const YAML::Node& map, const std::string& ctx, const char* key, bool& out) const;
  void optString(const YAML::Node& map, const std::string& ctx, const char* key, std::string& out) const;
  template <std::size_t N, class T>
  void optList(const YAML::Node& map, const std::string& ctx, const char* key, std::array<T, N>& out) const {
    const YAML::Node n = map[key];
    if (!n.IsDefined() || n.IsNull()) return;
    const std::string k = join(ctx, key);
    if (!n.IsSequence() || n.size() != N) fail(n, k, "must be a list of " + std::to_string(N) + " numbers");
    for (std::size_t i = 0; i < N; ++i) {
      const std::string ki = k + "[" + std::to_string(i) + "]";
      if constexpr (std::is_integral_v<T>) {
        out[i] = integer(n[i], ki);
      } else {
        out[i] = number(n[i], ki);
      }
    }
  }

  static std::string join(const std::string& ctx, const char* key) { return ctx.empty() ? key : ctx + "." + key; }

 private:
  std::string source_;
};

}  // namespace rotamag
