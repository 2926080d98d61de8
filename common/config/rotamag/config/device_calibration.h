#pragma once
// A device's calibration as the field planner uses it (seed ch.2 sec.4.3): the three mobility parameters
// of eq 41, the net weight, and the limits that belong to the device (step-out frequency, field magnitude).
// Stored as a human-readable YAML file per device, validated on load.
#include <string>
#include "rotamag/control/velocity_control.h"

namespace rotamag {

// How fast the device's axis x_h follows a step of the field's rotation axis x~ at the hover Omega
// (rotamag calibrate axis-response; issue 8). Absent (time_constant = 0) for calibrations made without it.
struct AxisResponse {
  double omega = 0;           // [rad/s] rotation speed of the measurement (the hover Omega)
  double step = 0;            // [rad] the step of x~
  double time_constant = 0;   // [s] 63 % of the step followed
  double steady_offset = 0;   // [rad] angle(x_h, x~) left after the step (steady state)
  double hover_offset = 0;    // [rad] angle(x_h, x~) in steady hover about the vertical
  bool measured() const { return time_constant > 0; }
};

struct DeviceCalibration {
  std::string device_id;
  HelicalMobility mobility;                        // d11, d22, e11
  double weight = 0;                               // net non-fluidic force magnitude |f| [N] (gravity less buoyancy)
  Vec3 gravity_direction = Vec3(0, 0, -1);         // g^ (unit)
  double step_out_frequency = 0;                   // [rad/s]: the planner never commands Omega above it
  double field_magnitude = 0.005;                  // [T] rotating-field magnitude to drive this device with
  double max_axis_rate = 0;                        // [rad/s] optional (0 = planner.yaml limits): how fast x~ may
                                                   // turn for this device's axis to follow it (calibration)
  AxisResponse axis_response;                      // optional (gains from the device, docs/physics.md)
  std::string source;                              // "model", "measured", "seed", ... (informational)

  void validate(const std::string& where) const;   // throws rotamag::ConfigError
};

DeviceCalibration loadDeviceCalibration(const std::string& path);
void saveDeviceCalibration(const DeviceCalibration& c, const std::string& path, const std::string& comment = "");

}  // namespace rotamag
