#pragma once
// Closed-loop gains from the device (issue 8). The ch.2 velocity solution assumes the swimmer's axis x_h is the
// commanded x~ (assumption (ii), sec.3); a real axis follows x~ with a lag. Measured as a first-order time
// constant tau (rotamag calibrate axis-response), the position loop around it is
//     p' = v,  v = model(x_h),  x_h -> x~ with lag tau:   L(s) = kp / (s (1 + tau s)),
// whose closed loop s^2 tau + s + kp = 0 has damping zeta = 1 / (2 sqrt(kp tau)): kp = 1 / (4 zeta^2 tau).
// The integral gain keeps the configured ratio to kp^2 (the same shape of the PI response, scaled in time); the
// axis rate stays the configured one (bounding it as well was tried and made things worse). Devices without an
// axis response in their calibration, and gains above the configured ones, keep the configured (planner.yaml)
// values: the configuration is the ceiling, the device can only lower it. docs/physics.md "Gains from the device".
#include <string>

#include "rotamag/config/device_calibration.h"
#include "rotamag/control/path_follower.h"
#include "rotamag/planner/velocity_planner.h"

namespace rotamag {

struct GainPolicy {
  bool from_device = true;   // planner.yaml closed_loop.gains: device | fixed
  double damping = 0.7071;   // zeta of the position loop around the axis lag
};

struct DeviceGains {
  double kp = 0;             // [1/s]
  double ki = 0;             // [1/s^2]
  double max_axis_rate = 0;  // [rad/s]
  bool derived = false;      // from the device's axis response (else the configured values)
  std::string summary;       // one line for the planner's log
};

DeviceGains deviceGains(const DeviceCalibration& calibration, const PathFollowerConfig& configured,
                        const PlannerLimits& limits, const GainPolicy& policy);

}  // namespace rotamag
