#include "rotamag/planner/magnet_planner.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <limits>
#include <stdexcept>

#include "rotamag/magnet/axis_map.h"
#include "rotamag/magnet/field_rotation.h"

namespace rotamag {

namespace {

constexpr double kNs = 1e-9;

std::string vec(const Vec3& v) {
  char b[96];
  std::snprintf(b, sizeof b, "[%.4g, %.4g, %.4g]", v.x(), v.y(), v.z());
  return b;
}

bool finiteNonZero(const Vec3& v) { return v.allFinite() && v.norm() > 1e-12; }

}  // namespace

void MagnetPlannerConfig::validate() const {
  auto pos = [](double v, const char* key) {
    if (!(std::isfinite(v) && v > 0)) throw std::invalid_argument(std::string("magnet planner: ") + key + " must be > 0");
  };
  pos(rate_hz, "rate_hz");
  pos(actuator_moment, "magnet.moment");
  pos(localization_timeout, "localization_timeout");
  pos(magnet_state_timeout, "magnet.state_timeout");
  pos(path_end_tolerance, "magnet.path_end_tolerance");
  pos(path_lookahead, "magnet.path_lookahead");
  if (!(sync_margin > 0 && sync_margin <= 1)) throw std::invalid_argument("magnet planner: sync_margin must be in (0, 1]");
  if (!device) throw std::invalid_argument("magnet planner: no device model");
  if (active_device.empty()) throw std::invalid_argument("magnet planner: no active_device");
  if (!(limits.box_min.array() < limits.box_max.array()).all())
    throw std::invalid_argument("magnet planner: magnet.box min must be below max on every axis");
  if (!(limits.sightline_clearance >= 0)) throw std::invalid_argument("magnet planner: sightline_clearance must be >= 0");
  lateral_search.validate();
}

MagnetPlanner::MagnetPlanner(MagnetPlannerConfig config, int64_t now_ns) : config_(std::move(config)) {
  config_.validate();
  m_d_ = config_.device->dynamics().dipole.norm();
  const double b_ref = 1e-3;  // any field: the step-out rate of ch.4 eq 18 is linear in |B|
  const double w_so = config_.device->stepOutRate(b_ref);
  if (!(m_d_ > 0) || !(w_so > 0)) throw std::invalid_argument("magnet planner: the device has no moment or step-out rate");
  drag_ = m_d_ * b_ref / w_so;
  period_ns_ = static_cast<int64_t>(std::llround(1e9 / config_.rate_hz));
  next_tick_ns_ = now_ns;
}

double MagnetPlanner::travelPerRadian(const Vec3& direction) const {
  if (!finiteNonZero(direction)) return 0;
  const device::FieldRotation f = config_.device->fieldRotationFor(direction.normalized());  // at 1 m/s
  return f.omega > 0 ? 1.0 / f.omega : 0.0;
}

CommandResult MagnetPlanner::task(const MagnetTask& t, int64_t now_ns, MagnetPlannerSink& sink) {
  auto reject = [&](const std::string& why) {
    sink.count("rejected_commands");
    sink.error("magnet task rejected: " + why);
    return CommandResult::reject(why);
  };
  // An empty device_id means the active device (a cancel or a task written for "whatever runs").
  if (!t.device_id.empty() && t.device_id != config_.active_device)
    return reject("device '" + t.device_id + "' is not the active device '" + config_.active_device + "'");
  if (!t.enable) {
    if (active_) finish(sink, "magnet task cancelled", false);
    send_disable_ = true;
    return CommandResult::accept();
  }
  if (!(std::isfinite(t.spin_rate) && t.spin_rate > 0)) return reject("spin_rate must be > 0 rad/s");
  if (!(std::isfinite(t.duration) && t.duration >= 0)) return reject("duration must be >= 0 s");
  if (!t.field_axis.allFinite() || !t.direction.allFinite()) return reject("field_axis / direction not finite");
  for (const Vec3& p : t.path)
    if (!p.allFinite()) return reject("path point not finite");
  if (t.path.size() == 1) return reject("a path needs at least 2 points");
  if (t.field_axis.isZero(0) && t.direction.isZero(0) && t.path.empty())
    return reject("give a field_axis, a direction or a path");
  MagnetTrajectory traj;
  switch (t.placement) {
    case MagnetPlacement::kRelative:
      if (!finiteNonZero(t.offset)) return reject("relative placement needs a non-zero offset p");
      break;
    case MagnetPlacement::kTrajectory:
      try {
        traj = MagnetTrajectory(t.trajectory);
      } catch (const std::invalid_argument& e) {
        return reject(e.what());
      }
      for (std::size_t i = 0; i < t.trajectory.size(); ++i)
        if (!withinReach(t.trajectory[i].position, config_.limits))
          return reject("trajectory waypoint " + std::to_string(i) + " " + vec(t.trajectory[i].position) +
                        " outside the magnet's box");
      break;
    case MagnetPlacement::kFixedAxis:
      if (!finiteNonZero(t.actuator_axis)) return reject("fixed_axis placement needs an actuator_axis");
      if (!(std::isfinite(t.distance) && t.distance > 0)) return reject("fixed_axis placement needs a distance > 0");
      break;
    default:
      return reject("unknown placement " + std::to_string(static_cast<int>(t.placement)));
  }
  if (static_cast<int>(t.profile) > static_cast<int>(SpinProfile::kLateralSearch))
    return reject("unknown spin profile " + std::to_string(static_cast<int>(t.profile)));
  task_ = t;
  if (!task_.field_axis.isZero(0)) task_.field_axis.normalize();
  trajectory_ = std::move(traj);
  if (t.profile == SpinProfile::kLateralSearch) search_ = LateralGainSearch(config_.lateral_search, t.spin_rate);
  active_ = true;
  send_disable_ = false;
  task_start_ns_ = now_ns;
  last_step_ns_ = now_ns;
  history_.clear();
  has_fixed_ = false;
  sink.count("magnet_tasks");
  sink.info("magnet task accepted for " + t.device_id);
  return CommandResult::accept();
}

void MagnetPlanner::pose(const std::string& device_id, const Vec3& position, int64_t frame_stamp_ns,
                         int64_t now_ns) {
  if (device_id != config_.active_device || !position.allFinite()) return;
  has_pose_ = true;
  device_ = position;
  pose_ns_ = now_ns;
  frame_stamp_ns_ = frame_stamp_ns;
  history_.emplace_back(now_ns, position);
  const int64_t keep = static_cast<int64_t>(2.0 * config_.lateral_search.window / kNs);
  while (history_.size() > 2 && now_ns - history_.front().first > keep) history_.pop_front();
}

void MagnetPlanner::magnetState(const Vec3& position, int64_t now_ns) {
  if (!position.allFinite()) return;
  has_magnet_ = true;
  magnet_ = position;
  magnet_ns_ = now_ns;
}

void MagnetPlanner::stopAll(MagnetPlannerSink& sink) {
  if (active_) finish(sink, "stop", false);
  send_disable_ = true;
}

void MagnetPlanner::finish(MagnetPlannerSink& sink, const std::string& why, bool as_error) {
  active_ = false;
  send_disable_ = true;
  if (as_error)
    sink.error(why);
  else
    sink.info(why);
}

Vec3 MagnetPlanner::pathDirection(const Vec3& device, bool& at_end) const {
  // Closest point on the polyline; the tangent of its segment, toward the end.
  const auto& path = task_.path;
  double best = std::numeric_limits<double>::infinity();
  std::size_t seg = 0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Vec3 d = path[i + 1] - path[i];
    const double len2 = d.squaredNorm();
    const double s = len2 > 0 ? std::clamp((device - path[i]).dot(d) / len2, 0.0, 1.0) : 0.0;
    const double dist = (device - (path[i] + s * d)).norm();
    if (dist < best) {
      best = dist;
      seg = i;
    }
  }
  const Vec3 d = path[seg + 1] - path[seg];
  at_end = seg + 2 == path.size() && (device - path.back()).dot(d) >= -config_.path_end_tolerance * d.norm();
  // Steer back onto the path: aim at the point one lookahead ahead along it (a device rolling on an open floor
  // drifts sideways; in a lumen the wall keeps it on and this changes nothing).
  const Vec3 t = d.normalized();
  const double s = std::clamp((device - path[seg]).dot(t), 0.0, d.norm());
  Vec3 across = path[seg] + s * t - device;
  across -= across.dot(t) * t;
  return (config_.path_lookahead * t + across).normalized();
}

void MagnetPlanner::step(int64_t now_ns, MagnetPlannerSink& sink) {
  if (now_ns < next_tick_ns_) return;
  // The next tick one period on; after a gap (or a clock that jumped, e.g. from the wall to model time at a
  // lock-step join) from now, not by counting periods.
  next_tick_ns_ = now_ns - next_tick_ns_ >= period_ns_ ? now_ns + period_ns_ : next_tick_ns_ + period_ns_;
  const double dt = std::max(0.0, (now_ns - last_step_ns_) * kNs);
  last_step_ns_ = now_ns;
  const std::string& id = config_.active_device;

  MagnetPlannerStatus st;
  st.device_id = &id;
  if (active_) {
    const bool fresh = has_pose_ && (now_ns - pose_ns_) * kNs <= config_.localization_timeout;
    if (!fresh) {
      finish(sink, has_pose_ ? "magnet task stopped: localization lost" : "magnet task stopped: no pose of " + id,
             true);
      sink.count("localization_timeouts");
    } else if (task_.duration > 0 && (now_ns - task_start_ns_) * kNs >= task_.duration) {
      finish(sink, "magnet task done (duration)", false);
    }
  }
  if (active_) {
    // The motion and the field axis (the device type's inverse, e.g. n x v for a rolling sphere).
    bool at_end = false;
    Vec3 direction = task_.direction;
    if (!task_.path.empty()) direction = pathDirection(device_, at_end);
    if (at_end) {
      finish(sink, "magnet task done: the device reached the path's end", false);
    } else {
      Vec3 w_h = task_.field_axis;
      if (w_h.isZero(0)) {
        const device::FieldRotation f = config_.device->fieldRotationFor(direction.normalized());
        w_h = f.axis_arbitrary ? last_field_axis_ : f.axis;
      }
      last_field_axis_ = w_h;
      // Where the magnet goes and about which axis it spins.
      MagnetAim aim;
      const bool magnet_fresh = has_magnet_ && (now_ns - magnet_ns_) * kNs <= config_.magnet_state_timeout;
      if (task_.placement == MagnetPlacement::kFixedAxis) {
        aim = aimFixedAxis(device_, w_h, task_.actuator_axis, task_.distance, config_.limits,
                           config_.actuator_moment, m_d_, direction, has_fixed_ ? &last_fixed_ : nullptr);
        if (aim.ok) {
          has_fixed_ = true;
          last_fixed_ = aim.magnet_position;
        }
      } else {
        const Vec3 target = task_.placement == MagnetPlacement::kRelative
                                ? Vec3(device_ - task_.offset)
                                : trajectory_.at((now_ns - task_start_ns_) * kNs);
        // eq 5 at the magnet's measured position: the axis must be right where the magnet is now.
        aim = aimFreeAxis(magnet_fresh ? magnet_ : target, device_, w_h);
        aim.magnet_position = target;
        if (aim.ok && !withinReach(target, config_.limits)) {
          aim.ok = false;
          aim.reason = "magnet target " + vec(target) + " outside the magnet's box";
        }
      }
      if (!aim.ok) {
        finish(sink, "magnet task stopped: " + aim.reason, true);
      } else {
        const Vec3 p = device_ - aim.magnet_position;
        st.sync_limit = config_.sync_margin * magnet::maxSyncActuatorSpeed(m_d_, drag_, config_.actuator_moment,
                                                                           aim.actuator_axis, p);
        double rate = task_.spin_rate;
        // The search's speed window: displacement along the motion over the last `window` seconds.
        const double per_rad = travelPerRadian(direction);
        if (history_.size() >= 2) {
          const int64_t window_ns = static_cast<int64_t>(config_.lateral_search.window / kNs);
          auto it = history_.begin();
          while (std::next(it) != history_.end() && history_.back().first - std::next(it)->first >= window_ns) ++it;
          const double span = (history_.back().first - it->first) * kNs;
          if (span > 0 && finiteNonZero(direction))
            st.measured_speed = (history_.back().second - it->second).dot(direction.normalized()) / span;
        }
        if (task_.profile == SpinProfile::kLateralSearch) {
          // Judged against the rate in force over the window, before the search changes it.
          rate = search_.update(dt, st.measured_speed, search_.rate() * per_rad);
        } else if (task_.profile == SpinProfile::kConstant && !task_.allow_step_out && rate > st.sync_limit) {
          rate = st.sync_limit;
          st.spin_limited = true;
        }
        st.expected_speed = rate * per_rad;
        MagnetPlannerSetpoint sp;
        sp.device_id = &id;
        sp.magnet_position = aim.magnet_position;
        sp.rotation_axis = aim.actuator_axis;
        sp.angular_velocity = rate;
        sp.lateral_law = task_.profile != SpinProfile::kConstant;
        sp.device_position = device_;
        sp.enable = true;
        sp.source_frame_stamp_ns = frame_stamp_ns_;
        sink.setpoint(sp);
        st.active = true;
        st.field_axis = w_h;
        st.magnet_target = aim.magnet_position;
        st.spin_rate = rate;
        st.candidates = aim.candidates;
        st.feasible = aim.feasible;
        st.step_outs = search_.stepOuts();
        if (magnet_fresh) {
          const Vec3 w = magnet::fieldAxisFromActuatorAxis(aim.actuator_axis, device_ - magnet_);  // eq 6
          st.field_axis_error = std::acos(std::clamp(w.dot(w_h), -1.0, 1.0));
        }
        st.note = task_.placement == MagnetPlacement::kFixedAxis ? aim.reason : "";
      }
    }
  }
  if (!active_ && send_disable_) {
    MagnetPlannerSetpoint sp;
    sp.device_id = &id;
    sp.enable = false;
    sink.setpoint(sp);
    send_disable_ = false;
  }
  st.placement = task_.placement;
  st.profile = task_.profile;
  sink.status(st);
}

}  // namespace rotamag
