#pragma once
// Another device on the simulated bench (rotamag-bench --device FILE, issue 8): a copy of the configuration
// folder in which the plant flies FILE and the localization sees its geometry, under the device ID the rest of
// the configuration uses (the scenario, planner and localization name one device). The planner's calibration
// is then computed from the copied plant (`rotamag calibrate model`) by the caller; this is the file part.
#include <string>

namespace rotamag::bench {

struct DeviceOverride {
  std::string config_dir;        // the copy
  std::string plant_config;      // <config_dir>/plant.yaml
  std::string calibration;       // the planner's calibration file in the copy (to be rewritten)
  double field_magnitude = 0;    // [T] of the original calibration (the planner's field)
  std::string device_id;         // the ID the copy's device file carries
};

// Copies `config_dir` to `out_config_dir` (replacing an earlier copy), writes `device_file` into its devices/
// folder with the plant's first device ID, and points plant.yaml's first device and localization.yaml's first
// device geometry at it. Throws PlantOverrideError (plant_override.h) naming the file on any problem.
DeviceOverride writeDeviceOverride(const std::string& config_dir, const std::string& device_file,
                                   const std::string& out_config_dir);

}  // namespace rotamag::bench
