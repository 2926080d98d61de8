#include "waypoints_file.h"

#include <cmath>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

namespace rotamag {

std::vector<PathWaypoint> loadWaypoints(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  // operator[] on a scalar or a sequence entry that is not a map throws yaml-cpp's own error (found by
  // tests/fuzz waypoints): check the shapes first.
  if (!root.IsMap()) throw std::runtime_error(path + ": the file must be a mapping with a 'waypoints' list");
  // Unknown keys are errors: a misspelt `speed` must not silently become a stop.
  auto onlyKeys = [&](const YAML::Node& map, const std::string& where, std::initializer_list<const char*> allowed) {
    for (const auto& kv : map) {
      const std::string k = kv.first.IsScalar() ? kv.first.as<std::string>() : std::string("?");
      bool ok = false;
      for (const char* a : allowed) ok = ok || k == a;
      if (!ok) {
        std::string list;
        for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        throw std::runtime_error(path + ":" + std::to_string(kv.first.Mark().line + 1) + ": " + where +
                                 "unknown key '" + k + "' (allowed: " + list + ")");
      }
    }
  };
  onlyKeys(root, "", {"waypoints"});
  const YAML::Node list = root["waypoints"];
  if (!list || !list.IsSequence() || list.size() == 0)
    throw std::runtime_error(path + ": 'waypoints' must be a non-empty list");
  std::vector<PathWaypoint> out;
  for (size_t i = 0; i < list.size(); ++i) {
    const YAML::Node w = list[i];
    if (!w.IsMap())
      throw std::runtime_error(path + ":" + std::to_string(w.Mark().line + 1) + ": waypoints[" + std::to_string(i) +
                               "] must be a mapping {position: [x, y, z], speed: s}");
    onlyKeys(w, "waypoints[" + std::to_string(i) + "]: ", {"position", "speed"});
    const YAML::Node p = w["position"];
    if (!p || !p.IsSequence() || p.size() != 3)
      throw std::runtime_error(path + ": waypoints[" + std::to_string(i) + "].position must be [x, y, z]");
    PathWaypoint pw;
    try {
      pw.position = Vec3(p[0].as<double>(), p[1].as<double>(), p[2].as<double>());
      pw.speed = w["speed"] ? w["speed"].as<double>() : 0.0;
    } catch (const YAML::Exception&) {
      throw std::runtime_error(path + ": waypoints[" + std::to_string(i) + "] has a non-numeric value");
    }
    if (!pw.position.allFinite() || !std::isfinite(pw.speed) || pw.speed < 0)
      throw std::runtime_error(path + ": waypoints[" + std::to_string(i) + "] is not finite or has a negative speed");
    out.push_back(pw);
  }
  return out;
}

}  // namespace rotamag
