#include "rotamag/planner/device_gains.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace rotamag {

DeviceGains deviceGains(const DeviceCalibration& c, const PathFollowerConfig& configured, const PlannerLimits& limits,
                        const GainPolicy& policy) {
  if (!(policy.damping > 0) || !std::isfinite(policy.damping))
    throw std::invalid_argument("gain policy: damping must be finite and > 0");
  DeviceGains g;
  g.kp = configured.kp;
  g.ki = configured.ki;
  g.max_axis_rate = c.max_axis_rate > 0 ? c.max_axis_rate : limits.max_axis_rate;
  std::ostringstream os;
  os.precision(3);
  if (policy.from_device && c.axis_response.measured()) {
    const double tau = c.axis_response.time_constant;
    const double kp_axis = 1.0 / (4 * policy.damping * policy.damping * tau);
    if (kp_axis < configured.kp) {
      g.kp = kp_axis;
      g.ki = configured.ki * (kp_axis / configured.kp) * (kp_axis / configured.kp);
      g.derived = true;
    }
    // The axis rate stays the configured one: bounding it to kp_axis (x~ no faster than the axis settles) was
    // tried and lost the measured swimmer's hover at x1.15 (147 um vs 25 um unbounded; docs/physics.md).
    os << "axis time constant " << tau << " s at " << c.axis_response.omega << " rad/s -> kp <= " << kp_axis
       << " /s (zeta " << policy.damping << "); ";
  } else {
    os << (policy.from_device ? "no axis response in the calibration; " : "gains: fixed; ");
  }
  os << "kp " << g.kp << " /s, ki " << g.ki << " /s^2, axis rate " << g.max_axis_rate << " rad/s"
     << (g.derived ? " (from the device)" : " (configured)");
  g.summary = os.str();
  return g;
}

}  // namespace rotamag
