// plant.yaml -> fluid, gravity and device-file list (for processes other than the plant).
#include "rotamag/config/environment_file.h"

namespace rotamag {

DeviceEnvironment readEnvironment(const YamlReader& y, const YAML::Node& root) {
  DeviceEnvironment e;
  const YAML::Node fluid = root["fluid"];
  if (fluid.IsDefined() && !fluid.IsNull()) {
    y.requireMap(fluid, "fluid");
    y.onlyKeys(fluid, "fluid", {"viscosity", "density"});
    e.fluid.viscosity = y.positive(fluid, "fluid", "viscosity", e.fluid.viscosity);
    e.fluid.density = y.number(fluid, "fluid", "density", e.fluid.density);
    if (e.fluid.density < 0) y.fail(fluid["density"], "fluid.density", "must be >= 0");
  }
  e.gravity = y.vec3(root, "", "gravity", e.gravity);
  return e;
}

PlantEnvironment loadPlantEnvironment(const std::string& plant_yaml) {
  const YamlReader y(plant_yaml);
  const YAML::Node root = loadYamlFile(plant_yaml);
  y.requireMap(root, "");
  PlantEnvironment p;
  p.source_file = plant_yaml;
  p.environment = readEnvironment(y, root);
  const YAML::Node devices = y.require(root, "", "devices");
  if (!devices.IsSequence() || devices.size() == 0) y.fail(devices, "devices", "must be a non-empty list");
  for (std::size_t k = 0; k < devices.size(); ++k) {
    const std::string ctx = "devices[" + std::to_string(k) + "]";
    y.requireMap(devices[k], ctx);
    p.device_files.push_back(resolveRelative(plant_yaml, y.requiredNonEmptyString(devices[k], ctx, "file")));
  }
  return p;
}

}  // namespace rotamag
