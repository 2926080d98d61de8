#include "rotamag/bench/magnet_plant_info.h"

#include <stdexcept>

#include <yaml-cpp/yaml.h>

namespace rotamag::bench {

namespace {

MagnetPlantInfo readInfo(const YAML::Node& root, const std::string& plant_yaml) {
  MagnetPlantInfo info;
  for (const auto& kv : root) info.keys.insert(kv.first.as<std::string>());
  bool found = false;
  for (const auto& s : root["field_sources"]) {
    if (!s["type"] || s["type"].as<std::string>() != "rotating_dipole") continue;
    found = true;
    if (s["spin_axis"]) {
      const auto a = s["spin_axis"].as<std::vector<double>>();
      if (a.size() != 3) throw std::runtime_error(plant_yaml + ": field_sources[].spin_axis needs 3 numbers");
      const Vec3 v(a[0], a[1], a[2]);
      if (!v.allFinite() || !(v.norm() > 0))
        throw std::runtime_error(plant_yaml + ": field_sources[].spin_axis must be finite and non-zero");
      info.holder_spin_axis = v.normalized();
    }
  }
  if (!found) throw std::runtime_error(plant_yaml + ": no rotating_dipole field source (not a magnet-rig plant)");
  for (const auto& d : root["devices"])
    if (d["file"]) info.device_files.insert(d["file"].as<std::string>());
  return info;
}

}  // namespace

MagnetPlantInfo readMagnetPlantInfo(const std::string& plant_yaml) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(plant_yaml);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(plant_yaml + ": " + e.what());
  }
  if (!root.IsMap()) throw std::runtime_error(plant_yaml + ": not a mapping");
  // A value of the wrong shape (spin_axis: {..}, file: [..]) let yaml-cpp's own error out (found by tests/fuzz
  // plant): file:line: what.
  try {
    return readInfo(root, plant_yaml);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(plant_yaml + (e.mark.is_null() ? "" : ":" + std::to_string(e.mark.line + 1)) + ": " +
                             e.msg);
  }
}

}  // namespace rotamag::bench
