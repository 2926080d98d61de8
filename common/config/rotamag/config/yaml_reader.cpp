#include "rotamag/config/yaml_reader.h"

#include <cmath>
#include <sstream>

namespace rotamag {

void YamlReader::fail(const YAML::Node& at, const std::string& key, const std::string& why) const {
  std::ostringstream os;
  os << source_;
  if (at.IsDefined() && at.Mark().line >= 0) os << ':' << at.Mark().line + 1;
  os << ": " << key << ": " << why;
  throw ConfigError(os.str());
}

void YamlReader::onlyKeys(const YAML::Node& map, const std::string& ctx,
                          std::initializer_list<const char*> allowed) const {
  for (auto it = map.begin(); it != map.end(); ++it) {
    const std::string k = it->first.as<std::string>();
    bool ok = false;
    for (const char* a : allowed) ok = ok || k == a;
    if (!ok) fail(it->first, ctx.empty() ? k : ctx + "." + k, "unknown key");
  }
}

YAML::Node YamlReader::require(const YAML::Node& map, const std::string& ctx, const char* key) const {
  const YAML::Node n = map[key];
  if (!n.IsDefined() || n.IsNull()) fail(map, join(ctx, key), "missing required key");
  return n;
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
    return n.as<int>();
  } catch (const YAML::Exception&) {
    fail(n, key, "must be an integer (got '" + n.Scalar() + "')");
  }
}

double YamlReader::positive(const YAML::Node& map, const std::string& ctx, const char* key) const {
  const std::string k = join(ctx, key);
  const YAML::Node n = require(map, ctx, key);
  const double v = number(n, k);
  if (!(v > 0.0)) fail(n, k, "must be > 0 (got " + n.Scalar() + ")");
  return v;
}

Vec3 YamlReader::vec3(const YAML::Node& n, const std::string& key) const {
  if (!n.IsSequence() || n.size() != 3) fail(n, key, "must be a list of 3 numbers");
  Vec3 v;
  for (int i = 0; i < 3; ++i) v[i] = number(n[i], key + "[" + std::to_string(i) + "]");
  return v;
}

void YamlReader::optNumber(const YAML::Node& map, const std::string& ctx, const char* key, double& out) const {
  const YAML::Node n = map[key];
  if (n.IsDefined() && !n.IsNull()) out = number(n, join(ctx, key));
}

void YamlReader::optInt(const YAML::Node& map, const std::string& ctx, const char* key, int& out) const {
  const YAML::Node n = map[key];
  if (n.IsDefined() && !n.IsNull()) out = integer(n, join(ctx, key));
}

void YamlReader::optBool(const YAML::Node& map, const std::string& ctx, const char* key, bool& out) const {
  const YAML::Node n = map[key];
  if (!n.IsDefined() || n.IsNull()) return;
  try {
    out = n.as<bool>();
  } catch (const YAML::Exception&) {
    fail(n, join(ctx, key), "must be true or false (got '" + (n.IsScalar() ? n.Scalar() : std::string("?")) + "')");
  }
}

void YamlReader::optString(const YAML::Node& map, const std::string& ctx, const char* key, std::string& out) const {
  const YAML::Node n = map[key];
  if (!n.IsDefined() || n.IsNull()) return;
  if (!n.IsScalar()) fail(n, join(ctx, key), "must be a string");
  out = n.Scalar();
}

}  // namespace rotamag
