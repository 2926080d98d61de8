#pragma once
// The fluid and gravity of a plant.yaml, and the device files it lists: what a device model needs besides its own
// file. The plant's reader (services/plant_sim, loadPlantConfig) uses readEnvironment for the same keys; other
// processes (the CLI's model calibration) read them here without the plant's library. Only these keys are checked
// here; the rest of the file is the plant's (its reader rejects unknown keys).
#include <string>
#include <vector>

#include "rotamag/config/yaml_reader.h"
#include "rotamag/device/device_model.h"

namespace rotamag {

// `fluid: {viscosity, density}` and `gravity: [x, y, z]` of a plant.yaml root (both optional: the defaults).
DeviceEnvironment readEnvironment(const YamlReader& y, const YAML::Node& root);

struct PlantEnvironment {
  std::string source_file;
  DeviceEnvironment environment;
  std::vector<std::string> device_files;  // `devices[k].file`, resolved against the plant.yaml's folder
};

// Throws ConfigError "path:line: key: reason".
PlantEnvironment loadPlantEnvironment(const std::string& plant_yaml);

}  // namespace rotamag
