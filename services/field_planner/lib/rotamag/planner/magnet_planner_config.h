#pragma once
// The field planner's configuration for the permanent-magnet rig (deploy/config/planner_magnet.yaml, `rig: magnet`).
// The coil rig's planner.yaml has `rig: coils` or no `rig` key (planner_config.h). Layout:
//   rig: magnet
//   rate_hz: 50
//   active_device: sphere1
//   plant: plant_magnet.yaml       the fluid and gravity the device model needs (its `fluid:`, `gravity:`)
//   device: devices/rolling_sphere.yaml   the active device's file (its type's inverse, moment and drag)
//   localization_timeout: 0.5
//   magnet: {moment, box_min, box_max, cameras, sightline_clearance, sync_margin, state_timeout,
//            path_end_tolerance}
//   lateral_search: {initial_rate, raise_rate, backoff, stepout_ratio, window, settle}
// Paths are relative to the file's folder. Unknown keys are errors (ConfigError "file:line: key: reason").
#include <string>

#include "rotamag/planner/magnet_planner.h"

namespace rotamag {

// "magnet" when the file says `rig: magnet`, else "coils" (the key's only other value); ConfigError otherwise.
std::string plannerRig(const std::string& path);

MagnetPlannerConfig loadMagnetPlannerConfig(const std::string& path);

}  // namespace rotamag
