#pragma once
// Field-planner configuration (deploy/config/planner.yaml).
#include <limits>
#include <string>
#include <vector>
#include "rotamag/control/path_follower.h"
#include "rotamag/config/device_calibration.h"
#include "rotamag/planner/device_gains.h"
#include "rotamag/planner/velocity_planner.h"

namespace rotamag {

struct PlannerConfig {
  double rate_hz = 50;                       // setpoint / status rate
  std::vector<DeviceCalibration> devices;    // one calibration file per device
  std::string active_device;                 // the device the (single, uniform) field serves
  PlannerLimits limits;
  // limits.workspace_min / _max: every goal and path waypoint must lie inside this box (world frame); a goal
  // beyond it is rejected, not flown at full speed out of the vial. Unbounded when the file gives none.
  Vec3 workspace_min = Vec3::Constant(-std::numeric_limits<double>::infinity());
  Vec3 workspace_max = Vec3::Constant(std::numeric_limits<double>::infinity());
  PathFollowerConfig closed_loop;            // position goals and paths on localized poses (kp, ki: ceilings)
  GainPolicy gains;                          // closed_loop.gains / damping: per-device gains (device_gains.h)
  double localization_timeout = 0.5;         // [s] no pose for this long -> stop commanding motion
  bool omega_about_localized_axis = false;  // closed loop: Omega least-squares about the localized x_h
                                            // (the axis the swimmer has), not the commanded x~ (issue 8)
  bool step_on_pose = true;                  // closed loop: step at once when a pose arrives (latency), not
                                             // only at rate_hz (docs/performance.md, end-to-end latency)
};

// Calibration paths are relative to the planner file's folder. Throws rotamag::ConfigError.
PlannerConfig loadPlannerConfig(const std::string& path);

}  // namespace rotamag
