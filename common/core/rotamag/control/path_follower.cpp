#include "rotamag/control/path_follower.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace rotamag {

void PathFollowerConfig::validate() const {
  auto pos = [](double v) { return std::isfinite(v) && v > 0; };
  if (!pos(kp) || !(std::isfinite(ki) && ki >= 0) || !pos(max_integral_velocity) || !pos(max_speed) ||
      !pos(default_speed) || !pos(tolerance))
    throw std::invalid_argument("path follower: gains, speeds and tolerance must be finite and > 0 (ki >= 0)");
  if (default_speed > max_speed) throw std::invalid_argument("path follower: default_speed above max_speed");
}

PathFollower::PathFollower(PathFollowerConfig config) : cfg_(config) { cfg_.validate(); }

void PathFollower::setPath(const std::vector<PathWaypoint>& waypoints, const Vec3& start, double tolerance) {
  if (waypoints.empty()) throw std::invalid_argument("path has no waypoints");
  if (!start.allFinite()) throw std::invalid_argument("start position is not finite");
  if (!std::isfinite(tolerance) || tolerance < 0)
    throw std::invalid_argument("path tolerance must be finite and >= 0 (0 = the configured " +
                                std::to_string(cfg_.tolerance * 1e6) + " um)");
  for (size_t i = 0; i < waypoints.size(); ++i) {
    const auto& w = waypoints[i];
    if (!w.position.allFinite() || !std::isfinite(w.speed) || w.speed < 0)
      throw std::invalid_argument("waypoint " + std::to_string(i) + " is not finite (or has a negative speed)");
    if (w.speed > cfg_.max_speed)
      throw std::invalid_argument("waypoint " + std::to_string(i) + " speed " + std::to_string(w.speed * 1e3) +
                                  " mm/s exceeds max_speed");
  }
  path_.clear();
  path_.push_back({start, 0.0});
  path_.insert(path_.end(), waypoints.begin(), waypoints.end());
  segment_ = 1;
  tolerance_ = tolerance > 0 ? tolerance : cfg_.tolerance;
  // A new path starting while the old one moved keeps the reference's velocity (no jump); the integral
  // holds the learned model error (e.g. a wrong viscosity), which a new path does not change.
  if (!active_) {
    ref_velocity_.setZero();
    correction_.setZero();
  }
  ref_ = start;
  active_ = true;
  out_ = PathFollowerOutput{};
  out_.reference = start;
}

void PathFollower::clear() {
  active_ = false;
  path_.clear();
  integral_.setZero();
  ref_velocity_.setZero();
  correction_.setZero();
  out_ = PathFollowerOutput{};
}

const PathFollowerOutput& PathFollower::step(const Vec3& measured, double dt) {
  if (!active_) return out_;
  if (!measured.allFinite() || !std::isfinite(dt) || dt < 0)
    throw std::invalid_argument("path follower: non-finite position or dt");

  // 1. The virtual reference: desired velocity along the current segment (plus a pull back onto its line),
  //    switching to the next segment early enough to round the corner within max_acceleration.
  Vec3 desired = Vec3::Zero();
  while (segment_ < path_.size()) {
    const Vec3 a = path_[segment_ - 1].position, b = path_[segment_].position;
    const Vec3 ab = b - a;
    const double len = ab.norm();
    const double speed = path_[segment_].speed > 0 ? path_[segment_].speed : cfg_.default_speed;
    if (len < 1e-12) {
      ++segment_;
      continue;
    }
    const Vec3 d = ab / len;
    const double remaining = (b - ref_).dot(d);
    Vec3 next_velocity = Vec3::Zero();  // at the last waypoint: stop
    if (segment_ + 1 < path_.size()) {
      const Vec3 bc = path_[segment_ + 1].position - b;
      const double next_speed = path_[segment_ + 1].speed > 0 ? path_[segment_ + 1].speed : cfg_.default_speed;
      if (bc.norm() > 1e-12) next_velocity = bc.normalized() * next_speed;
    }
    // Distance covered while the velocity turns from speed*d to next_velocity at max_acceleration.
    const double turn_time = (next_velocity - speed * d).norm() / cfg_.max_acceleration;
    const double lead = 0.5 * speed * turn_time;  // the turn cuts the corner symmetrically
    if (remaining <= lead) {
      if (segment_ + 1 < path_.size()) {
        ++segment_;
        continue;
      }
      // Last segment: brake to stop at b (v^2 = 2 a s), then hold.
      const double s = std::max(0.0, remaining);
      const double v_brake = std::sqrt(2.0 * cfg_.max_acceleration * s);
      desired = d * std::min(speed, v_brake) + cfg_.lateral_gain * ((b - ref_) - (b - ref_).dot(d) * d);
      if (s <= 1e-9) ++segment_;
      break;
    }
    const Vec3 off_line = (ref_ - a) - (ref_ - a).dot(d) * d;
    desired = speed * d - cfg_.lateral_gain * off_line;
    break;
  }
  const bool at_end = segment_ >= path_.size();
  if (at_end) desired = cfg_.lateral_gain * (path_.back().position - ref_);
  const Vec3 dv = desired - ref_velocity_;
  const double dv_max = cfg_.max_acceleration * dt;
  ref_velocity_ += dv.norm() <= dv_max ? dv : Vec3(dv.normalized() * dv_max);
  ref_ += ref_velocity_ * dt;

  // 2. PI on the position error, anti-windup, low-pass on the correction.
  const Vec3 e = ref_ - measured;
  Vec3 trial_integral = integral_ + e * dt;
  Vec3 i_term = cfg_.ki * trial_integral;
  if (i_term.norm() > cfg_.max_integral_velocity) {
    i_term *= cfg_.max_integral_velocity / i_term.norm();
    trial_integral = cfg_.ki > 0 ? Vec3(i_term / cfg_.ki) : Vec3::Zero();
  }
  const Vec3 raw = cfg_.kp * e + i_term;
  const double alpha = dt / (cfg_.correction_time_constant + dt);
  const Vec3 correction = correction_ + alpha * (raw - correction_);
  Vec3 v = ref_velocity_ + correction;
  if (v.norm() > cfg_.max_speed) {
    v *= cfg_.max_speed / v.norm();  // saturated: do not integrate (conditional integration)
  } else {
    integral_ = trial_integral;
  }
  correction_ = correction;

  out_.velocity = v;
  out_.reference = ref_;
  out_.error = e;
  out_.feedforward = ref_velocity_;
  out_.segment = std::min(segment_, path_.size() - 1);
  out_.reference_at_end = at_end;
  out_.arrived = at_end && (path_.back().position - measured).norm() <= tolerance_;
  return out_;
}

}  // namespace rotamag
