#include "rotamag/control/rotating_field.h"

#include <algorithm>
#include <cmath>

namespace rotamag {
namespace {

constexpr double kTwoPi = 2 * kPi;

double wrapPhase(double phi) {
  phi = std::fmod(phi, kTwoPi);
  return phi < 0 ? phi + kTwoPi : phi;
}

// Moves `value` towards `target` by at most `max_step`; lands exactly on the target.
double slew(double value, double target, double max_step) {
  const double d = target - value;
  if (std::abs(d) <= max_step) return target;
  return value + std::copysign(max_step, d);
}

// One turn of `axis` towards `target` along their great circle by at most `max_angle` [rad]; `e` is carried by
// the same rotation (parallel transport along the great circle). Antiparallel axes turn about e, which the
// turn then leaves in place. Returns the angle turned; `turn_axis` is the rotation axis used.
double turnTowards(Vec3& axis, Vec3& e, const Vec3& target, double max_angle, Vec3& turn_axis) {
  const Vec3 c = axis.cross(target);
  const double s = c.norm();
  const double angle = std::atan2(s, axis.dot(target));
  if (angle <= 0) return 0;
  turn_axis = s > 1e-12 ? Vec3(c / s) : e;
  const double alpha = std::min(angle, max_angle);
  const Eigen::AngleAxisd r(alpha, turn_axis);
  e = r * e;
  axis = alpha == angle ? target : Vec3((r * axis).normalized());
  return alpha;
}

void orthonormalise(const Vec3& axis, Vec3& e) {
  e -= e.dot(axis) * axis;
  e.normalize();
}

}  // namespace

RotatingFieldSynthesizer::RotatingFieldSynthesizer(const RotatingFieldLimits& limits) : limits_(limits) {
  reset();
}

Vec3 RotatingFieldSynthesizer::perpendicularTo(const Vec3& axis) {
  // The world axis least aligned with `axis`, made normal to it.
  Eigen::Index i = 0;
  axis.cwiseAbs().minCoeff(&i);
  Vec3 e = Vec3::Unit(i);
  orthonormalise(axis, e);
  return e;
}

void RotatingFieldSynthesizer::reset(const Vec3& axis, const Vec3& direction) {
  const double n = axis.norm();
  axis_ = std::isfinite(n) && n > 1e-12 ? Vec3(axis / n) : Vec3::UnitZ();
  direction_ = direction;
  const Vec3 in_plane = direction_ - direction_.dot(axis_) * axis_;
  if (!in_plane.allFinite() || in_plane.norm() < 1e-9 * std::max(1.0, direction_.norm())) {
    direction_ = perpendicularTo(axis_);
  } else {
    direction_ = in_plane.normalized();
  }
  omega_ = 0;
  magnitude_ = 0;
  phase_ = 0;
  phase_correction_ = 0;
  swing_amplitude_ = 0;
  swing_time_ = 0;
  swing_offset_ = 0;
  ramping_ = false;
  ramp_rate_ = limits_.ramp_down_rate;
  target_axis_ = axis_;
  target_omega_ = 0;
  target_magnitude_ = 0;
  last_dt_ = 0;
  magnitude_before_step_ = 0;
  angular_velocity_.setZero();
  rotation_rate_bound_ = 0;
  field_.setZero();
  field_rate_.setZero();
}

bool RotatingFieldSynthesizer::axisSettled() const { return axis_ == target_axis_; }

void RotatingFieldSynthesizer::setTarget(const Vec3& axis, double omega, double magnitude) {
  const double n = axis.norm();
  if (std::isfinite(n) && n > 1e-12) target_axis_ = axis / n;
  if (std::isfinite(omega)) target_omega_ = omega;
  if (std::isfinite(magnitude)) target_magnitude_ = std::max(0.0, magnitude);
  ramping_ = false;
  if (!isZero() && target_axis_.dot(axis_) < 0) {
    // The same field in the representation nearer the present one: reverse the spin, keep the plane.
    target_axis_ = -target_axis_;
    target_omega_ = -target_omega_;
  }
  if (isZero()) {
    // No field to keep continuous: take the axis (and any pending phase correction) at once.
    Vec3 turn_axis;
    turnTowards(axis_, direction_, target_axis_, kPi, turn_axis);
    direction_ = Eigen::AngleAxisd(phase_correction_, axis_) * direction_;
    phase_ = wrapPhase(phase_ + phase_correction_);
    phase_correction_ = 0;
    orthonormalise(axis_, direction_);
    angular_velocity_ = omega_ * axis_;
    updateOutput(0.0, angular_velocity_);
  }
}

bool RotatingFieldSynthesizer::setPhaseReference(const Vec3& reference) {
  if (!reference.allFinite()) return false;
  const double s = reference.cwiseAbs().maxCoeff();
  if (!(s > 0)) return false;
  const Vec3 r = reference / s;  // pre-scaled: no overflow of the norm for huge references
  const double n = r.norm();
  Vec3 u = r - r.dot(target_axis_) * target_axis_;
  if (u.norm() < 1e-6 * n) return false;  // parallel to the axis: no in-plane direction
  u.normalize();
  if (isZero()) {
    axis_ = target_axis_;
    direction_ = u;
    phase_ = 0;
    phase_correction_ = 0;
    updateOutput(0.0, omega_ * axis_);
    return true;
  }
  // Where e arrives once the axis has turned to the target (the turn preserves the phase about the axis:
  // R_turn R_axis(phi) = R_target(phi) R_turn), and the signed angle from there to u about the target axis.
  Vec3 a = axis_;
  Vec3 e = direction_;
  Vec3 turn_axis;
  turnTowards(a, e, target_axis_, kPi, turn_axis);
  const double delta = std::atan2(target_axis_.dot(e.cross(u)), e.dot(u));
  phase_correction_ = delta;
  phase_ = wrapPhase(-delta);
  return true;
}

void RotatingFieldSynthesizer::rampToZero() { rampToZero(limits_.ramp_down_rate); }

void RotatingFieldSynthesizer::rampToZero(double rate) {
  ramping_ = true;
  ramp_rate_ = std::isfinite(rate) && rate > 0 ? rate : limits_.ramp_down_rate;
}

void RotatingFieldSynthesizer::step(double dt) {
  if (!(dt > 0) || !std::isfinite(dt)) return;
  last_dt_ = dt;
  magnitude_before_step_ = magnitude_;

  // Omega and |B| slew (seed ch.2 sec.5 (iii): bounded changes the swimmer can follow).
  const double omega_before = omega_;
  omega_ = slew(omega_, target_omega_, limits_.max_omega_accel * dt);
  if (ramping_) {
    magnitude_ = slew(magnitude_, 0.0, ramp_rate_ * dt);
  } else {
    magnitude_ = slew(magnitude_, target_magnitude_, limits_.max_magnitude_rate * dt);
  }

  // Axis: great-circle turn at <= max_axis_rate, e parallel-transported with it.
  Vec3 turn_axis = Vec3::Zero();
  const double turned = turnTowards(axis_, direction_, target_axis_, limits_.max_axis_rate * dt, turn_axis);

  // Phase: Omega (trapezoidal, exact for a linear slew) plus the slewed phase-reference correction.
  const double correction = std::clamp(phase_correction_, -limits_.max_phase_rate * dt, limits_.max_phase_rate * dt);
  phase_correction_ -= correction;
  // Axis hold (RotatingFieldLimits::hold_below_omega): the swing's increment joins the phase.
  double swing = 0;
  if (limits_.hold_below_omega > 0 || swing_amplitude_ > 0) {
    const double a_max = limits_.hold_swing_amplitude;
    const double target =
        limits_.hold_below_omega > 0 ? a_max * std::max(0.0, 1.0 - std::abs(omega_) / limits_.hold_below_omega) : 0.0;
    swing_amplitude_ = slew(swing_amplitude_, target, 2.0 * a_max * dt);
    const double period = 1.0 / limits_.hold_swing_frequency;
    swing_time_ = std::fmod(swing_time_ + dt, period);
    const double offset = swing_amplitude_ * std::sin(kTwoPi * limits_.hold_swing_frequency * swing_time_);
    swing = offset - swing_offset_;
    swing_offset_ = offset;
  }
  const double dphi = 0.5 * (omega_before + omega_) * dt + correction + swing;
  direction_ = Eigen::AngleAxisd(dphi, axis_) * direction_;
  orthonormalise(axis_, direction_);
  phase_ = wrapPhase(phase_ + dphi);

  // de/dt = (dphi/dt) x~ x e + (turn rate) n x e: the exact derivative of the composed rotation.
  const Vec3 w = (omega_ + (correction + swing) / dt) * axis_ + (turned / dt) * turn_axis;
  rotation_rate_bound_ = std::abs(omega_ + (correction + swing) / dt) + turned / dt;
  updateOutput((magnitude_ - magnitude_before_step_) / dt, w);
}

bool RotatingFieldSynthesizer::limitMagnitude(double ceiling) {
  if (!std::isfinite(ceiling)) return false;
  ceiling = std::max(0.0, ceiling);
  if (magnitude_ <= ceiling) return false;
  magnitude_ = ceiling;
  const double rate = last_dt_ > 0 ? (magnitude_ - magnitude_before_step_) / last_dt_ : 0.0;
  updateOutput(rate, angular_velocity_);
  return true;
}

void RotatingFieldSynthesizer::updateOutput(double magnitude_rate, const Vec3& angular_velocity) {
  angular_velocity_ = angular_velocity;
  field_ = magnitude_ * direction_;
  field_rate_ = magnitude_rate * direction_ + magnitude_ * angular_velocity.cross(direction_);
}

}  // namespace rotamag
