#include "rotamag/planner/velocity_planner.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

namespace rotamag {

namespace {

// One great-circle turn of `axis` towards `target` by at most `max_angle` [rad] (both unit, angle <= 90 deg).
Vec3 turnTowards(const Vec3& axis, const Vec3& target, double max_angle) {
  const Vec3 c = axis.cross(target);
  const double s = c.norm();
  const double angle = std::atan2(s, axis.dot(target));
  if (angle <= max_angle || s < 1e-15) return target;
  return (Eigen::AngleAxisd(max_angle, c / s) * axis).normalized();
}

}  // namespace

VelocityPlanner::VelocityPlanner(DeviceCalibration calibration, PlannerLimits limits)
    : cal_(std::move(calibration)), limits_(limits) {
  cal_.validate("planner calibration for '" + cal_.device_id + "'");
  if (!(limits_.max_speed > 0) || !(limits_.max_acceleration > 0) || !(limits_.step_out_margin > 0) ||
      limits_.step_out_margin > 1.0 || !(limits_.max_axis_rate > 0) || !std::isfinite(limits_.max_axis_rate))
    throw std::invalid_argument(
        "planner limits: max_speed, max_acceleration, max_axis_rate > 0 and 0 < step_out_margin <= 1");
  max_axis_rate_ = cal_.max_axis_rate > 0 ? cal_.max_axis_rate : limits_.max_axis_rate;
}

void VelocityPlanner::setRequestedVelocity(const Vec3& velocity) {
  if (!velocity.allFinite()) throw std::invalid_argument("velocity command is not finite");
  if (velocity.norm() > limits_.max_speed)
    throw std::invalid_argument("velocity command " + std::to_string(velocity.norm() * 1e3) +
                                " mm/s exceeds max_speed " + std::to_string(limits_.max_speed * 1e3) + " mm/s");
  if (!out_.active) smoothed_.setZero();  // (re)start from hover
  out_.requested_velocity = velocity;
  out_.active = true;
}

void VelocityPlanner::setMeasuredAxis(const Vec3& axis) {
  const double n = axis.norm();
  if (!axis.allFinite() || !(n > 0.5) || n > 2) return;  // not a unit axis: ignored
  measured_axis_ = axis / n;
  has_measured_axis_ = true;
}

void VelocityPlanner::stop() {
  out_ = PlannerOutput{};
  smoothed_.setZero();
  have_axis_ = false;
}

double VelocityPlanner::omegaFor(const Vec3& v, Vec3* axis) const {
  const HelicalVelocitySolution s = solveHelicalVelocity(v, cal_.gravity_direction, cal_.weight, cal_.mobility);
  if (axis) *axis = s.axis;
  return s.omega;
}

Vec3 VelocityPlanner::solutionAxisNear(const Vec3& v) const {
  const HelicalVelocitySolution s = solveHelicalVelocity(v, cal_.gravity_direction, cal_.weight, cal_.mobility);
  if (!have_axis_) return s.axis;
  if (s.axis_arbitrary) return axis_;  // v = d22 f: every axis solves eq 54, keep the present one
  return s.axis.dot(axis_) < 0 ? Vec3(-s.axis) : s.axis;
}

double VelocityPlanner::omegaAbout(const Vec3& v, const Vec3& axis) const {
  return helicalOmegaForAxis(v, axis, cal_.gravity_direction, cal_.weight, cal_.mobility);
}

const PlannerOutput& VelocityPlanner::step(double dt) {
  if (!out_.active) return out_;
  if (!(dt >= 0) || !std::isfinite(dt)) throw std::invalid_argument("planner step: dt must be finite and >= 0");

  // Acceleration cap on the velocity vector (seed ch.2 sec.5 (iii)): never ask for rapid pitch changes.
  const Vec3 delta = out_.requested_velocity - smoothed_;
  const double max_step = limits_.max_acceleration * dt;
  smoothed_ += (delta.norm() <= max_step) ? delta : Vec3(delta.normalized() * max_step);

  // Step-out guard (ch.2 sec.5 (i)) on the solution: scale the velocity down, keeping its direction, until
  // |Omega| fits (bisection on the scale; s = 0 is hover). Above step-out the swimmer loses synchrony.
  const double omega_max = limits_.step_out_margin * cal_.step_out_frequency;
  Vec3 target_velocity = smoothed_;
  out_.step_out_limited = false;
  if (omegaFor(smoothed_, nullptr) > omega_max) {
    out_.step_out_limited = true;
    if (omegaFor(Vec3::Zero(), nullptr) > omega_max) {
      target_velocity.setZero();  // even hovering needs more: spin as fast as allowed about the hover axis
    } else {
      double lo = 0.0, hi = 1.0;
      for (int i = 0; i < 40; ++i) {
        const double mid = 0.5 * (lo + hi);
        (omegaFor(mid * smoothed_, nullptr) <= omega_max ? lo : hi) = mid;
      }
      target_velocity = lo * smoothed_;
    }
  }

  // ch.2 sec.3 algorithm (eq 54 solved for x~, Omega), in the representation continuous with the last step;
  // the axis turns at a bounded rate, Omega is the best for the axis as it is.
  const Vec3 target_axis = solutionAxisNear(target_velocity);
  axis_ = have_axis_ ? turnTowards(axis_, target_axis, max_axis_rate_ * dt) : target_axis;
  have_axis_ = true;
  out_.axis_settled = axis_ == target_axis;
  out_.axis = axis_;
  // About the axis the device has, where it is localized (in the commanded axis' hemisphere: the same spin).
  out_.omega_about_measured_axis = has_measured_axis_;
  const Vec3 propulsion_axis =
      has_measured_axis_ ? Vec3(measured_axis_.dot(axis_) < 0 ? -measured_axis_ : measured_axis_) : axis_;
  out_.omega_unlimited = omegaAbout(smoothed_, propulsion_axis);
  double omega = omegaAbout(target_velocity, propulsion_axis);
  if (std::abs(omega) > omega_max) {  // while turning the best Omega may exceed the guard: clamp it
    omega = std::copysign(omega_max, omega);
    out_.step_out_limited = true;
  }
  out_.omega = omega;
  out_.commanded_velocity = target_velocity;
  out_.model_velocity = helicalVelocity(propulsion_axis, omega, cal_.gravity_direction, cal_.weight, cal_.mobility);
  return out_;
}

}  // namespace rotamag
