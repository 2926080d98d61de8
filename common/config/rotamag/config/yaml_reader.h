#pragma once
// Validated accessors over yaml-cpp nodes, shared by every configuration loader (coils, drive, planner, plant,
// device, camera rig, calibration, localization). Every failure throws ConfigError "file:line: key.path: reason",
// so a typo or a bad value stops the load instead of silently keeping a default.
//
// Naming:
//   X(node, key)                    the node must be there and be an X; `key` is its full path for messages.
//   requiredX(map, ctx, key)        map[key] must be present (not null) and be an X.
//   X(map, ctx, key, fallback, ...) map[key] is optional: absent or null -> `fallback` (returned unchecked).
// `ctx` is the key path of `map` ("" at the top level); messages name join(ctx, key).
#include <yaml-cpp/yaml.h>

#include <array>
#include <climits>
#include <cstddef>
#include <initializer_list>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "rotamag/config/coil_config.h"  // ConfigError
#include "rotamag/util/types.h"

namespace rotamag {

class YamlReader {
 public:
  // `source` is the file name put in front of every message.
  explicit YamlReader(std::string source) : source_(std::move(source)) {}
  const std::string& source() const { return source_; }

  // Throws ConfigError "source:line: key: why" (no line when `at` is undefined).
  [[noreturn]] void fail(const YAML::Node& at, const std::string& key, const std::string& why) const;

  // --- structure ---
  // `n` must be a map; key "" is reported as "(top level)".
  void requireMap(const YAML::Node& n, const std::string& key) const;
  // `map` must be a map with no key outside `allowed` (a misspelt limit must not silently keep its default);
  // the message lists the allowed keys.
  void onlyKeys(const YAML::Node& map, const std::string& ctx, std::initializer_list<const char*> allowed) const;
  // map[key] present and not null; false for an absent (undefined or null) map, so optional sections need no guard.
  bool has(const YAML::Node& map, const char* key) const;
  YAML::Node require(const YAML::Node& map, const std::string& ctx, const char* key) const;

  // --- a node that must be there ---
  double number(const YAML::Node& n, const std::string& key) const;  // finite
  int integer(const YAML::Node& n, const std::string& key) const;    // integral, within int
  Vec3 vec3(const YAML::Node& n, const std::string& key) const;      // list of 3 finite numbers
  std::vector<double> numbers(const YAML::Node& n, const std::string& key, std::size_t count) const;

  // --- required keys ---
  double requiredNumber(const YAML::Node& map, const std::string& ctx, const char* key) const;
  double requiredPositive(const YAML::Node& map, const std::string& ctx, const char* key) const;  // > 0
  std::string requiredString(const YAML::Node& map, const std::string& ctx, const char* key) const;  // may be ""
  std::string requiredNonEmptyString(const YAML::Node& map, const std::string& ctx, const char* key) const;
  std::vector<double> requiredNumbers(const YAML::Node& map, const std::string& ctx, const char* key,
                                      std::size_t count) const;

  // --- optional keys (absent or null -> fallback) ---
  // Checked against the closed range [lo, hi] when given.
  double number(const YAML::Node& map, const std::string& ctx, const char* key, double fallback,
                double lo = -std::numeric_limits<double>::infinity(),
                double hi = std::numeric_limits<double>::infinity()) const;
  int integer(const YAML::Node& map, const std::string& ctx, const char* key, int fallback, int lo = INT_MIN,
              int hi = INT_MAX) const;
  double positive(const YAML::Node& map, const std::string& ctx, const char* key, double fallback) const;  // > 0
  bool boolean(const YAML::Node& map, const std::string& ctx, const char* key, bool fallback) const;
  std::string string(const YAML::Node& map, const std::string& ctx, const char* key,
                     const std::string& fallback) const;
  Vec3 vec3(const YAML::Node& map, const std::string& ctx, const char* key, const Vec3& fallback) const;
  // A list of exactly N numbers (integers when T is integral).
  template <std::size_t N, class T>
  std::array<T, N> list(const YAML::Node& map, const std::string& ctx, const char* key,
                        const std::array<T, N>& fallback) const {
    if (!has(map, key)) return fallback;
    const YAML::Node n = map[key];
    const std::string k = join(ctx, key);
    if (!n.IsSequence() || n.size() != N) fail(n, k, "must be a list of " + std::to_string(N) + " numbers");
    std::array<T, N> out;
    for (std::size_t i = 0; i < N; ++i) {
      const std::string ki = k + "[" + std::to_string(i) + "]";
      if constexpr (std::is_integral_v<T>) {
        out[i] = integer(n[i], ki);
      } else {
        out[i] = number(n[i], ki);
      }
    }
    return out;
  }

  static std::string join(const std::string& ctx, const std::string& key) {
    return ctx.empty() ? key : ctx + "." + key;
  }

 private:
  // Optional number (T floating) or integer (T integral) in [lo, hi]: the body of number() and integer().
  template <class T>
  T ranged(const YAML::Node& map, const std::string& ctx, const char* key, T fallback, T lo, T hi) const;

  std::string source_;
};

// Parses a YAML file; a missing file or a syntax error becomes ConfigError naming the file (and line).
YAML::Node loadYamlFile(const std::string& path);

// `relative` resolved against the folder of `base_file` and normalised; absolute and empty paths pass through.
std::string resolveRelative(const std::string& base_file, const std::string& relative);

}  // namespace rotamag
