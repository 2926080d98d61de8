#pragma once
// Per-device velocity planning for a helical swimmer: the operator's desired velocity, smoothed by an
// acceleration cap (seed ch.2 sec.5 (iii)), turned into a field rotation axis x~ and speed Omega by the
// ch.2 sec.3 algorithm, with a step-out guard (ch.2 sec.5 (i): |Omega| never above the step-out frequency).
//
// Continuity (issue 8): (x~, Omega) and (-x~, -Omega) are the same field, so the planner keeps the sign of the
// axis nearer its previous one and lets Omega change sign (a descent through free-sinking speed reverses the
// spin, it does not turn the swimmer over). The axis turns towards the solution at <= max_axis_rate (a rate
// the swimmer's axis can follow, seed ch.2 sec.5 (iii) and assumption (ii)); meanwhile Omega is the least-
// squares best for the present axis (helicalOmegaForAxis). At the non-unique point v = d22 f the axis is
// kept and Omega is the one that solves eq 54 about it: no fixed fallback axis.
#include "rotamag/config/device_calibration.h"

namespace rotamag {

struct PlannerLimits {
  double max_speed = 2e-3;          // [m/s] requests above are rejected
  double max_acceleration = 1e-4;   // [m/s^2] cap on the change of the commanded velocity vector
  double step_out_margin = 0.95;    // |Omega| <= margin * step_out_frequency
  double max_axis_rate = kPi / 2;   // [rad/s] turn rate of the commanded axis x~ (a device calibration's
                                    // max_axis_rate, when set, takes precedence)
};

struct PlannerOutput {
  Vec3 requested_velocity = Vec3::Zero();   // latest accepted request
  Vec3 commanded_velocity = Vec3::Zero();   // after the acceleration cap and the step-out guard
  Vec3 model_velocity = Vec3::Zero();       // eq 54 for (axis, omega): = commanded_velocity once the axis has
                                            // settled and the guard did not clamp a turning axis' Omega
  Vec3 axis = Vec3::UnitZ();                // x~ (continuous: turns at <= max_axis_rate while active)
  double omega = 0;                         // signed Omega after the guard [rad/s]
  double omega_unlimited = 0;               // signed Omega the capped velocity alone would need about axis
  bool axis_settled = true;                 // axis equals the solution's (false while turning)
  bool omega_about_measured_axis = false;   // omega was solved about the localized x_h
  bool step_out_limited = false;
  bool active = false;                      // false: no field should be commanded
};

class VelocityPlanner {
 public:
  VelocityPlanner(DeviceCalibration calibration, PlannerLimits limits);

  // Throws std::invalid_argument (nothing changes) for non-finite or too fast requests.
  void setRequestedVelocity(const Vec3& velocity);
  // Stop commanding motion: inactive until the next request; the smoothed velocity restarts from hover.
  void stop();

  // The device's axis x_h as localized (closed loop), or none. While set, Omega is the least-squares best about
  // the device's actual axis, not the commanded one: the swimmer propels along the axis it has (seed ch.2
  // assumption (ii) holds only once x_h has followed x~, which at low Omega takes seconds; issue 8).
  void setMeasuredAxis(const Vec3& axis);
  void clearMeasuredAxis() { has_measured_axis_ = false; }

  // Advances the acceleration-capped velocity by dt and solves for the field.
  const PlannerOutput& step(double dt);

  const PlannerOutput& output() const { return out_; }
  const DeviceCalibration& calibration() const { return cal_; }
  const PlannerLimits& limits() const { return limits_; }

 private:
  double omegaFor(const Vec3& v, Vec3* axis) const;
  Vec3 solutionAxisNear(const Vec3& v) const;   // +-x~ of eq 54 nearer axis_ (axis_ itself where arbitrary)
  double omegaAbout(const Vec3& v, const Vec3& axis) const;

  DeviceCalibration cal_;
  PlannerLimits limits_;
  double max_axis_rate_ = 0;      // [rad/s] effective (device calibration, else limits)
  Vec3 smoothed_ = Vec3::Zero();
  Vec3 axis_ = Vec3::UnitZ();     // present commanded axis
  bool have_axis_ = false;        // false: the next step takes the solution's axis at once (field at zero)
  Vec3 measured_axis_ = Vec3::UnitZ();
  bool has_measured_axis_ = false;
  PlannerOutput out_;
};

}  // namespace rotamag
