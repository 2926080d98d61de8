#pragma once
// Magnet tasks from a YAML file (`rotamag magnet task FILE`), the operator's side of idl/magnet.idl MagnetTask
// (docs/magnet.md). SI units, rad/s. Keys:
//   device_id: sphere1                 optional (the planner's active device)
//   placement: relative | trajectory | fixed_axis
//   field_axis: [x, y, z]              optional: the field's rotation axis at the device
//   direction: [x, y, z]               optional: the device's desired motion (the field axis follows from it)
//   path: [[x, y, z], ...]             optional: the device's path (e.g. a lumen's centreline)
//   offset: [x, y, z]                  relative: p, the device relative to the magnet [m]
//   trajectory: [{position: [x, y, z], speed: s}, ...]   trajectory: the magnet's path
//   actuator_axis: [x, y, z]           fixed_axis
//   distance: 0.15                     fixed_axis [m]
//   spin_rate: 1.2                     [rad/s]
//   profile: constant | lateral_law | lateral_search     optional, constant
//   allow_step_out: false              optional
//   duration: 0                        optional [s], 0 = until the path's end or a cancel
// Unknown keys are errors (ConfigError "file:line: key: reason"); the planner validates the rest.
#include <string>
#include <vector>

#include "rotamag/util/types.h"

namespace rotamag {

struct MagnetTaskSpec {
  std::string device_id;
  int placement = 0;                  // 0 relative, 1 trajectory, 2 fixed_axis (idl MagnetPlacement)
  Vec3 field_axis = Vec3::Zero();
  Vec3 direction = Vec3::Zero();
  std::vector<Vec3> path;
  Vec3 offset = Vec3::Zero();
  std::vector<std::pair<Vec3, double>> trajectory;  // (position, speed)
  Vec3 actuator_axis = Vec3::Zero();
  double distance = 0;
  double spin_rate = 0;
  int profile = 0;                    // 0 constant, 1 lateral_law, 2 lateral_search (idl SpinProfile)
  bool allow_step_out = false;
  double duration = 0;
};

MagnetTaskSpec loadMagnetTask(const std::string& path);

}  // namespace rotamag
