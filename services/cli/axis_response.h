#pragma once
// The axis-response calibration (issue 8): how fast a helical swimmer's axis x_h follows a step of the field's
// rotation axis x~ at its hover rotation speed. The ch.2 algorithm assumes x_h = x~ (assumption (ii), sec.3);
// at a low hover Omega the axis follows only slowly, and the closed loop must not ask it to turn faster
// (docs/physics.md "Gains from the device"). The experiment is behind SwimmerExperiment, like sec.4.3's.
#include <string>
#include <vector>

#include "calibrate_swimmer.h"
#include "rotamag/config/device_calibration.h"

namespace rotamag {

struct AxisResponseSettings {
  double step_angle = 0.35;   // [rad] tilt of x~ away from the hover axis (20 deg)
  double settle_time = 8.0;   // [s] hover about the vertical before the step
  double record_time = 20.0;  // [s] after the step
  double align_omega = 0;     // [rad/s] alignment spin before settling (0 = the hover Omega only)
  double align_time = 3.0;    // [s]
};

// The step response of the instantaneous angle e(t) = angle(x_h, x~) after the step: e at the step, its steady
// value (mean over whole turns of the record's last third; a helix's axis cones once per turn) and the first time
// e - e_inf falls to (e0 - e_inf) / e and stays there on average over the next turn: a first-order time constant
// read off the record rather than fitted, so a response that is not exponential still gets an honest number.
struct AxisStepAnalysis {
  double initial_error = 0;   // [rad] e at the step (= the step plus the hover misalignment)
  double steady_error = 0;    // [rad] e_inf
  double time_constant = 0;   // [s] first time e - e_inf <= (e0 - e_inf) / e; +inf if never
  double hover_offset = 0;    // [rad] mean angle(x_h, up) over the settle record's last half
  double mean_axis_offset = 0;// [rad] angle(turn-averaged x_h, up) over the same window
};

AxisStepAnalysis analyseAxisStep(const std::vector<AxisSample>& before, const std::vector<AxisSample>& after,
                                 const Vec3& hover_axis, const Vec3& stepped_axis, double period);

struct AxisResponseResult {
  AxisResponse response;      // what goes into the device calibration
  AxisStepAnalysis analysis;
  std::string report;
};

// Hovers the device about the vertical at its hover Omega (from the calibration's d11 W / e11, eq 54), steps x~
// by step_angle towards a horizontal direction and records x_h. Throws if the axis never follows.
AxisResponseResult measureAxisResponse(SwimmerExperiment& experiment, const DeviceCalibration& calibration,
                                       const AxisResponseSettings& settings);

}  // namespace rotamag
