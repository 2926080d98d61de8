#pragma once
// Phase-continuous synthesis of the rotating uniform field of seed ch.2 sec.3: the field rotates about the
// axis x~ at Omega, B(t) = |B| (u cos(phi) + w sin(phi)), w = x~ x u, dphi/dt = Omega (idl/coil.idl).
//
// The synthesiser never jumps: axis changes become rate-limited turns along the great circle towards the
// target, with the in-plane field direction e parallel-transported by the same rotation (seed ch.2 sec.5 (iii):
// steering commands must be smooth so the swimmer's axis can follow x~); Omega and |B| are slewed; a phase
// reference is slewed in as an extra rotation about the axis. Pure, allocation-free, no I/O.
//
// Omega is signed: (x~, Omega) and (-x~, -Omega) are the same rotating field. A target is taken in the
// representation nearer the present axis (x~_target . x~ >= 0), so a reversal of the spin sense slews Omega
// through zero with the rotation plane kept, B and dB/dt continuous, instead of turning the plane over by 180
// degrees (which would turn a helical swimmer over sideways, issue 8; docs/decisions.md).
#include "rotamag/util/types.h"

namespace rotamag {

struct RotatingFieldLimits {
  double max_axis_rate = kPi / 2;        // [rad/s] turn rate of the rotation axis
  double max_omega_accel = 2 * kPi * 60; // [rad/s^2] slew of Omega
  double max_magnitude_rate = 0.05;      // [T/s] slew of |B| towards a target
  double ramp_down_rate = 0.05;          // [T/s] rampToZero() default rate (watchdog, disable)
  double max_phase_rate = kPi;           // [rad/s] extra rotation about the axis that applies a phase reference
  // Axis hold at low |Omega| (issue 8): a static field holds the magnet but leaves a helical swimmer free to
  // turn about the field direction, so near Omega = 0 (a descent at free-sinking speed) its axis wanders. Below
  // hold_below_omega the field swings back and forth in its plane, phase + a sin(2 pi f t) with
  // a = hold_swing_amplitude (1 - |Omega| / hold_below_omega): the magnet sweeps the plane, which pins the
  // helix axis to its normal x~, while the mean rotation (and so the propulsion, linear in Omega) is Omega's.
  // 0 = off. The amplitude slews at <= 2 hold_swing_amplitude per second, so dB/dt stays continuous.
  double hold_below_omega = 0;           // [rad/s]
  double hold_swing_amplitude = 0.6;     // [rad]
  double hold_swing_frequency = 2.0;     // [Hz]
};

// Mutable state of one synthesised field. The limits are copied in (const for the object's lifetime).
class RotatingFieldSynthesizer {
 public:
  explicit RotatingFieldSynthesizer(const RotatingFieldLimits& limits = {});

  // Zero magnitude, Omega = 0, the given axis and in-plane direction (projected and normalised; a direction
  // parallel to the axis is replaced by any perpendicular one). Targets follow the state.
  void reset(const Vec3& axis = Vec3::UnitZ(), const Vec3& direction = Vec3::UnitX());

  // New target: unit axis (normalised here; a zero/non-finite axis keeps the previous target axis),
  // signed Omega [rad/s], magnitude >= 0 [T]. Cancels a ramp to zero. When the output is at exactly zero
  // magnitude, the axis is taken at once as given (there is no field to keep continuous); otherwise the
  // target is flipped to (-axis, -Omega) if that is nearer the present axis, and the axis is turned to it.
  void setTarget(const Vec3& axis, double omega, double magnitude);

  // Phase reference (a non-zero vector): e is to become its projection on the plane normal to the target axis.
  // Applied at once if the output is at zero magnitude, else slewed in at <= max_phase_rate along the shorter
  // way. Returns false (and changes nothing) if the reference is zero, non-finite or parallel to the axis.
  bool setPhaseReference(const Vec3& reference);

  // Magnitude -> 0 at `rate` [T/s] (default limits().ramp_down_rate), rotation continuing; setTarget resumes.
  void rampToZero();
  void rampToZero(double rate);

  // Advances by dt [s] > 0: Omega and |B| slew, the axis turns, e rotates by the phase increment.
  void step(double dt);

  // Caps the present magnitude at `ceiling` [T] at once (the allocator's feasibility bound for the present
  // axis and Omega); the drop is folded into fieldRate() as part of the last step. Returns true if it acted.
  bool limitMagnitude(double ceiling);

  // Output of the last step.
  const Vec3& field() const { return field_; }           // B = |B| e [T]
  const Vec3& fieldRate() const { return field_rate_; }  // dB/dt [T/s] at the end of the last step

  // State.
  const Vec3& axis() const { return axis_; }             // unit
  const Vec3& direction() const { return direction_; }   // e: unit, normal to axis
  double omega() const { return omega_; }               // signed [rad/s]
  double magnitude() const { return magnitude_; }
  double phase() const { return phase_; }                // [rad] in [0, 2 pi): angle of e from the reference
  bool isZero() const { return magnitude_ == 0.0; }
  bool rampingToZero() const { return ramping_; }
  bool axisSettled() const;                              // axis equals the target axis
  double remainingPhaseCorrection() const { return phase_correction_; }
  double swingAmplitude() const { return swing_amplitude_; }  // [rad] present axis-hold swing
  // |dphi/dt| + axis turn rate of the last step [rad/s]: an upper bound on |de/dt|, the rotation speed the
  // allocator must budget voltage for (>= omega() during phase slews and axis turns).
  double rotationRateBound() const { return rotation_rate_bound_; }

  // Targets.
  const Vec3& targetAxis() const { return target_axis_; }
  double targetOmega() const { return target_omega_; }
  double targetMagnitude() const { return target_magnitude_; }

  const RotatingFieldLimits& limits() const { return limits_; }

 private:
  void updateOutput(double magnitude_rate, const Vec3& angular_velocity);
  static Vec3 perpendicularTo(const Vec3& axis);

  RotatingFieldLimits limits_;
  Vec3 axis_ = Vec3::UnitZ();
  Vec3 direction_ = Vec3::UnitX();
  double omega_ = 0;
  double magnitude_ = 0;
  double phase_ = 0;
  double phase_correction_ = 0;   // [rad] still to be added about the axis (phase reference)
  double swing_amplitude_ = 0;    // [rad] axis hold: present amplitude
  double swing_time_ = 0;         // [s] axis hold: time of its sine (wrapped at whole periods)
  double swing_offset_ = 0;       // [rad] axis hold: a sin(2 pi f t) at the last step
  bool ramping_ = false;
  double ramp_rate_ = 0;

  Vec3 target_axis_ = Vec3::UnitZ();
  double target_omega_ = 0;
  double target_magnitude_ = 0;

  // Last step, kept so limitMagnitude can recompute the rate.
  double last_dt_ = 0;
  double magnitude_before_step_ = 0;
  Vec3 angular_velocity_ = Vec3::Zero();
  double rotation_rate_bound_ = 0;

  Vec3 field_ = Vec3::Zero();
  Vec3 field_rate_ = Vec3::Zero();
};

}  // namespace rotamag
