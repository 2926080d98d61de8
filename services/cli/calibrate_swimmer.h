#pragma once
// The swimmer characterisation of seed ch.2 sec.4.3, as a routine: sink with the axis vertical (a11),
// sink with it horizontal (a22), find the rotation speed that hovers (b11); then d11 = 1/a11, d22 = 1/a22,
// e11 = -b11/a11. The experiment itself (fields and position measurements) is behind an interface, so the
// routine runs against the DDS bench, a real rig, or a model in a unit test.
#include <functional>
#include <string>
#include <vector>
#include "rotamag/config/device_calibration.h"

namespace rotamag {

struct AxisSample {
  double t = 0;                 // [s]
  Vec3 axis = Vec3::UnitX();    // x_h (unit, world)
};

class SwimmerExperiment {
 public:
  virtual ~SwimmerExperiment() = default;
  // Align the swimmer's axis with `axis` (a field rotating about it at align_omega), then rotate at `omega`
  // about it (omega = 0: hold a static field so omega_device = 0), let it settle and return the measured
  // mean world velocity [m/s].
  virtual Vec3 measureVelocity(const Vec3& axis, double omega) = 0;
  // Rotate about `axis` at `omega` for `seconds` (omega = 0: a static field) and return the device's axis x_h
  // as measured meanwhile (issue 8's axis-response calibration). Default: the experiment cannot see the axis.
  virtual std::vector<AxisSample> recordAxis(const Vec3& axis, double omega, double seconds);
};

struct SwimmerCalibrationSettings {
  std::string device_id = "swimmer1";
  double weight = 0;                          // net |f| [N] (seed: 8.9 mg -> 8.7e-5 N; less buoyancy if any)
  Vec3 gravity_direction = Vec3(0, 0, -1);
  double probe_omega = 10.0;                  // [rad/s] first rotation speed of the hover search
  double step_out_frequency = 0;              // [rad/s] copied into the result (not measured here)
  double field_magnitude = 0.005;             // [T]
  int hover_refinements = 2;                  // secant steps on the hover speed
};

struct SwimmerCalibrationResult {
  DeviceCalibration calibration;
  double a11 = 0, a22 = 0, b11 = 0;           // N s/m, N s/m, N s (sec.4.3's quantities)
  double hover_omega = 0;                     // [rad/s]
  double residual_hover_speed = 0;            // vertical speed measured at hover_omega [m/s]
  std::string report;                         // human-readable log of the measurements
};

SwimmerCalibrationResult calibrateHelicalSwimmer(SwimmerExperiment& experiment,
                                                 const SwimmerCalibrationSettings& settings);

}  // namespace rotamag
