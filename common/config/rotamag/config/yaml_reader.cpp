#include "rotamag/config/yaml_reader.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace rotamag {

void YamlReader::fail(const YAML::Node& at, const std::string& key, const std::string& why) const {
  std::ostringstream os;
  os << source_;
  if (at.IsDefined() && at.Mark().line >= 0) os << ':' << at.Mark().line + 1;
  os << ": " << key << ": " << why;
  throw ConfigError(os.str());
}

void YamlReader::requireMap(const YAML::Node& n, const std::string& key) const {
  if (!n.IsMap()) fail(n, key.empty() ? "(top level)" : key, "must be a map");
}

void YamlReader::onlyKeys(const YAML::Node& map, const std::string& ctx,
                          std::initializer_list<const char*> allowed) const {
  requireMap(map, ctx);
  for (auto it = map.begin(); it != map.end(); ++it) {
    if (!it->first.IsScalar()) fail(it->first, ctx.empty() ? "(top level)" : ctx, "keys must be plain names");
    const std::string k = it->first.Scalar();
    bool ok = false;
    for (const char* a : allowed) ok = ok || k == a;
    if (!ok) {
      std::string list;
      for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
      fail(it->first, join(ctx, k), "unknown key (allowed: " + list + ")");
    }
  }
}

bool YamlReader::has(const YAML::Node& map, const char* key) const {
  if (!map.IsDefined() || map.IsNull()) return false;
  const YAML::Node n = map[key];
  return n.IsDefined() && !n.IsNull();
}

YAML::Node YamlReader::require(const YAML::Node& map, const std::string& ctx, const char* key) const {
  if (!has(map, key)) fail(map, join(ctx, key), "missing required key");
  return map[key];
}

double YamlReader::number(const YAML::Node& n, const std::string& key) const {
  if (!n.IsScalar()) fail(n, key, "must be a number");
  double v = 0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(n, key, "must be a number (got '" + n.Scalar() + "')");
  }
  if (!std::isfinite(v)) fail(n, key, "must be finite (got '" + n.Scalar() + "')");
  return v;
}

int YamlReader::integer(const YAML::Node& n, const std::string& key) const {
  if (!n.IsScalar()) fail(n, key, "must be an integer");
  try {
    return n.as<int>();  // also takes 0x.. and 0o..
  } catch (const YAML::Exception&) {
  }
  // 1e3 is an integer too; 1.5, 'abc' and values beyond int are not.
  double v = 0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    v = NAN;
  }
  if (!(std::isfinite(v) && std::floor(v) == v && v >= INT_MIN && v <= INT_MAX))
    fail(n, key, "must be an integer (got '" + n.Scalar() + "')");
  return static_cast<int>(v);
}

std::vector<double> YamlReader::numbers(const YAML::Node& n, const std::string& key, std::size_t count) const {
  if (!n.IsSequence() || n.size() != count) fail(n, key, "must be a list of " + std::to_string(count) + " numbers");
  std::vector<double> out(count);
  for (std::size_t i = 0; i < count; ++i) out[i] = number(n[i], key + "[" + std::to_string(i) + "]");
  return out;
}

Vec3 YamlReader::vec3(const YAML::Node& n, const std::string& key) const {
  const std::vector<double> v = numbers(n, key, 3);
  return Vec3(v[0], v[1], v[2]);
}

double YamlReader::requiredNumber(const YAML::Node& map, const std::string& ctx, const char* key) const {
  return number(require(map, ctx, key), join(ctx, key));
}

double YamlReader::requiredPositive(const YAML::Node& map, const std::string& ctx, const char* key) const {
  require(map, ctx, key);
  return positive(map, ctx, key, 0.0);
}

std::string YamlReader::requiredString(const YAML::Node& map, const std::string& ctx, const char* key) const {
  const YAML::Node n = require(map, ctx, key);
  if (!n.IsScalar()) fail(n, join(ctx, key), "must be a string");
  return n.Scalar();
}

std::string YamlReader::requiredNonEmptyString(const YAML::Node& map, const std::string& ctx,
                                               const char* key) const {
  const YAML::Node n = require(map, ctx, key);
  if (!n.IsScalar() || n.Scalar().empty()) fail(n, join(ctx, key), "must be a non-empty string");
  return n.Scalar();
}

std::vector<double> YamlReader::requiredNumbers(const YAML::Node& map, const std::string& ctx, const char* key,
                                                std::size_t count) const {
  return numbers(require(map, ctx, key), join(ctx, key), count);
}

template <class T>
T YamlReader::ranged(const YAML::Node& map, const std::string& ctx, const char* key, T fallback, T lo, T hi) const {
  if (!has(map, key)) return fallback;
  const YAML::Node n = map[key];
  const std::string k = join(ctx, key);
  T v;
  if constexpr (std::is_integral_v<T>) {
    v = integer(n, k);
  } else {
    v = number(n, k);
  }
  if (v < lo || v > hi) {
    std::ostringstream os;
    os << "value " << v << " outside [" << lo << ", " << hi << "]";
    fail(n, k, os.str());
  }
  return v;
}

double YamlReader::number(const YAML::Node& map, const std::string& ctx, const char* key, double fallback, double lo,
                          double hi) const {
  return ranged(map, ctx, key, fallback, lo, hi);
}

int YamlReader::integer(const YAML::Node& map, const std::string& ctx, const char* key, int fallback, int lo,
                        int hi) const {
  return ranged(map, ctx, key, fallback, lo, hi);
}

double YamlReader::positive(const YAML::Node& map, const std::string& ctx, const char* key, double fallback) const {
  if (!has(map, key)) return fallback;
  const YAML::Node n = map[key];
  const double v = number(n, join(ctx, key));
  if (!(v > 0.0)) fail(n, join(ctx, key), "must be > 0 (got " + n.Scalar() + ")");
  return v;
}

bool YamlReader::boolean(const YAML::Node& map, const std::string& ctx, const char* key, bool fallback) const {
  if (!has(map, key)) return fallback;
  const YAML::Node n = map[key];
  try {
    return n.as<bool>();
  } catch (const YAML::Exception&) {
    fail(n, join(ctx, key), "must be true or false (got '" + (n.IsScalar() ? n.Scalar() : std::string("?")) + "')");
  }
}

std::string YamlReader::string(const YAML::Node& map, const std::string& ctx, const char* key,
                               const std::string& fallback) const {
  if (!has(map, key)) return fallback;
  const YAML::Node n = map[key];
  if (!n.IsScalar()) fail(n, join(ctx, key), "must be a string");
  return n.Scalar();
}

Vec3 YamlReader::vec3(const YAML::Node& map, const std::string& ctx, const char* key, const Vec3& fallback) const {
  if (!has(map, key)) return fallback;
  return vec3(map[key], join(ctx, key));
}

YAML::Node loadYamlFile(const std::string& path) {
  if (!std::ifstream(path)) throw ConfigError(path + ": cannot open file");
  // A folder opens but cannot be read: libstdc++ then throws std::ios_failure (found by tests/fuzz localization,
  // a device path "devices/").
  if (std::filesystem::is_directory(path)) throw ConfigError(path + ": is a folder, not a file");
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(path + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": " + e.what());
  }
}

std::string resolveRelative(const std::string& base_file, const std::string& relative) {
  namespace fs = std::filesystem;
  if (relative.empty() || fs::path(relative).is_absolute()) return relative;
  return (fs::path(base_file).parent_path() / relative).lexically_normal().string();
}

}  // namespace rotamag
