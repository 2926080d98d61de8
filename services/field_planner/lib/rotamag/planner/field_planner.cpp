#include "rotamag/planner/field_planner.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "rotamag/config/coil_config.h"

namespace rotamag {

namespace {

PlannerLimits limitsWith(PlannerLimits l, const DeviceGains& g) {
  l.max_axis_rate = g.max_axis_rate;
  return l;
}

PathFollowerConfig followerWith(PathFollowerConfig f, const DeviceGains& g) {
  f.kp = g.kp;
  f.ki = g.ki;
  return f;
}

}  // namespace

FieldPlanner::Device::Device(const DeviceCalibration& cal, const PlannerConfig& config)
    : gains(deviceGains(cal, config.closed_loop, config.limits, config.gains)),
      planner(cal, limitsWith(config.limits, gains)),
      follower(followerWith(config.closed_loop, gains)) {}

FieldPlanner::FieldPlanner(const PlannerConfig& config, int64_t now_ns) : config_(config) {
  if (!(config_.rate_hz > 0)) throw ConfigError("planner: rate_hz must be > 0");
  if (config_.devices.empty()) throw ConfigError("planner: no devices");
  for (const auto& cal : config_.devices) {
    auto [it, inserted] = devices_.try_emplace(cal.device_id, cal, config_);
    if (!inserted) throw ConfigError("planner: device '" + cal.device_id + "' listed twice");
    it->second.last_step_ns = now_ns;
  }
  if (!devices_.count(config_.active_device))
    throw ConfigError("planner: active_device '" + config_.active_device + "' has no calibration");
  period_ns_ = static_cast<int64_t>(1e9 / config_.rate_hz);
  next_tick_ns_ = now_ns + period_ns_;
}

const PlannerOutput& FieldPlanner::output(const std::string& device_id) const {
  return devices_.at(device_id).planner.output();
}

const DeviceGains& FieldPlanner::gains(const std::string& device_id) const { return devices_.at(device_id).gains; }

bool FieldPlanner::positionMode(const std::string& device_id) const {
  return devices_.at(device_id).position_mode;
}

void FieldPlanner::stopDevice(Device& d) {
  d.position_mode = false;
  d.lease_timeout = 0;
  d.follower.clear();
  d.planner.stop();
  send_disable_ = true;
}

CommandResult FieldPlanner::velocityCommand(const std::string& device_id, const Vec3& velocity, PlannerSink& sink,
                                            const VelocityLease& lease) {
  auto it = devices_.find(device_id);
  if (it == devices_.end()) {
    sink.count("rejected_commands");
    const std::string why = "unknown device '" + device_id + "'";
    sink.error("velocity command for " + why);
    return CommandResult::reject(why);
  }
  if (!(std::isfinite(lease.timeout) && lease.timeout >= 0)) {
    sink.count("rejected_commands");
    const std::string why = "timeout must be a finite number of seconds >= 0";
    sink.error("velocity command rejected: " + why);
    return CommandResult::reject(why);
  }
  try {
    it->second.planner.setRequestedVelocity(velocity);
  } catch (const std::exception& e) {
    sink.count("rejected_commands");
    sink.error(std::string("velocity command rejected: ") + e.what());
    return CommandResult::reject(e.what());
  }
  Device& d = it->second;
  d.position_mode = false;  // an operator velocity overrides a path
  d.follower.clear();
  d.lease_timeout = lease.timeout;
  d.lease_start_ns = lease.now_ns;
  sink.count("velocity_commands");
  return CommandResult::accept();
}

bool FieldPlanner::pose(const std::string& device_id, const Vec3& position, int64_t frame_stamp_ns, int64_t now_ns,
                        PlannerSink& sink, const Vec3* axis) {
  auto it = devices_.find(device_id);
  if (it == devices_.end()) return false;  // poses of devices the planner does not steer are not its business
  if (!position.allFinite()) {
    sink.count("rejected_poses");
    return false;
  }
  Device& d = it->second;
  d.has_pose = true;
  d.position = position;
  d.pose_time_ns = now_ns;
  d.frame_stamp_ns = frame_stamp_ns;
  d.has_axis = axis != nullptr && axis->allFinite() && std::abs(axis->norm() - 1) < 0.1;
  if (d.has_axis) d.axis = axis->normalized();
  sink.count("poses");
  return config_.step_on_pose && d.position_mode && device_id == config_.active_device;
}

CommandResult FieldPlanner::goal(const std::string& device_id, const std::vector<GoalWaypoint>& waypoints,
                                 double tolerance, bool hold_last, int64_t now_ns, PlannerSink& sink) {
  auto it = devices_.find(device_id);
  if (it == devices_.end()) {
    sink.count("rejected_commands");
    const std::string why = "unknown device '" + device_id + "'";
    sink.error("position goal for " + why);
    return CommandResult::reject(why);
  }
  Device& d = it->second;
  if (waypoints.empty()) {  // cancel: stop commanding motion
    stopDevice(d);
    sink.count("goals_cancelled");
    return CommandResult::accept();
  }
  const double age = (now_ns - d.pose_time_ns) * 1e-9;
  if (!d.has_pose || age > config_.localization_timeout) {
    sink.count("rejected_commands");
    const std::string why =
        d.has_pose ? "localized pose too old (" + std::to_string(age) + " s; closed loop needs rotamag/device/pose)"
                   : "no localized pose (closed loop needs rotamag/device/pose)";
    sink.error("position goal for '" + device_id + "' rejected: " + why);
    return CommandResult::reject(why);
  }
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    const Vec3& p = waypoints[i].position;
    if (p.allFinite() && ((p.array() < config_.workspace_min.array()).any() ||
                          (p.array() > config_.workspace_max.array()).any())) {
      sink.count("rejected_commands");
      const Vec3 lo = config_.workspace_min * 1e3, hi = config_.workspace_max * 1e3;
      char why[256];
      std::snprintf(why, sizeof why,
                    "waypoint %zu (%.3f, %.3f, %.3f) mm lies outside the workspace [%.3f, %.3f] x [%.3f, %.3f] x "
                    "[%.3f, %.3f] mm (limits.workspace_min/max)",
                    i, p.x() * 1e3, p.y() * 1e3, p.z() * 1e3, lo.x(), hi.x(), lo.y(), hi.y(), lo.z(), hi.z());
      sink.error(std::string("position goal rejected: ") + why);
      return CommandResult::reject(why);
    }
  }
  std::vector<PathWaypoint> wps;
  wps.reserve(waypoints.size());
  for (const auto& w : waypoints) wps.push_back({w.position, w.speed});
  try {
    d.follower.setPath(wps, d.position, tolerance);
  } catch (const std::exception& e) {
    sink.count("rejected_commands");
    sink.error(std::string("position goal rejected: ") + e.what());
    return CommandResult::reject(e.what());
  }
  d.planner.setRequestedVelocity(Vec3::Zero());
  d.position_mode = true;
  d.hold_last = hold_last;
  d.lease_timeout = 0;
  sink.count("goals");
  return CommandResult::accept();
}

void FieldPlanner::stopAll(PlannerSink& sink) {
  for (auto& [id, d] : devices_) stopDevice(d);
  sink.count("stops");
}

void FieldPlanner::step(int64_t now_ns, PlannerSink& sink) {
  const bool tick = now_ns >= next_tick_ns_;
  if (tick) next_tick_ns_ = std::max(next_tick_ns_ + period_ns_, now_ns + period_ns_ / 4);
  for (auto& [id, d] : devices_) {
    if (!tick && id != config_.active_device) continue;  // a pose step serves the active device only
    stepDevice(id, d, now_ns, tick, sink);
  }
}

void FieldPlanner::stepDevice(const std::string& id, Device& d, int64_t now_ns, bool tick, PlannerSink& sink) {
  VelocityPlanner& planner = d.planner;
  // Activity as last reported: a cancel or stop between steps (an operator command) is reported on this step.
  const bool was_active = d.reported_active;
  const double dt = std::max<int64_t>(0, now_ns - d.last_step_ns) * 1e-9;
  d.last_step_ns = now_ns;
  Vec3 position_error = Vec3::Zero();
  // Closed loop: Omega about the localized axis (closed_loop.omega_about_localized_axis), while poses are fresh.
  if (d.position_mode && d.has_axis && config_.omega_about_localized_axis) {
    planner.setMeasuredAxis(d.axis);
  } else {
    planner.clearMeasuredAxis();
  }
  if (!d.position_mode && d.lease_timeout > 0 && planner.output().active &&
      (now_ns - d.lease_start_ns) * 1e-9 > d.lease_timeout) {
    // The velocity command's lease ran out (teleop killed, or its dead-man released): stop as on a cancel.
    const double age = (now_ns - d.lease_start_ns) * 1e-9;
    stopDevice(d);
    sink.count("velocity_timeouts");
    sink.info("velocity command for '" + id + "' expired (no newer command for " + std::to_string(age) +
              " s, timeout " + std::to_string(d.lease_timeout) + " s): motion stopped until a new command");
  }
  if (d.position_mode) {
    const double age = (now_ns - d.pose_time_ns) * 1e-9;
    if (age > config_.localization_timeout) {
      // Loss of localization: stop commanding motion, drive to its safe state; resume only on a new command.
      stopDevice(d);
      sink.count("localization_lost");
      sink.error("localization lost for '" + id + "': no pose for " + std::to_string(age) +
                 " s; motion stopped until a new command");
    } else {
      try {
        const PathFollowerOutput& f = d.follower.step(d.position, dt);
        position_error = f.error;
        if (f.arrived && !d.hold_last) {
          // Goal reached and not to be held: stop commanding motion (the drive goes to zero).
          stopDevice(d);
          sink.count("goals_reached");
          sink.info("'" + id + "' reached its goal; not holding (hold_last = false)");
        } else {
          planner.setRequestedVelocity(f.velocity);
        }
      } catch (const std::exception& e) {
        sink.error(std::string("closed loop: ") + e.what());
        stopDevice(d);
      }
    }
  }
  const PlannerOutput* out = nullptr;
  try {
    out = &planner.step(dt);
  } catch (const std::exception& e) {
    sink.error(std::string("planner step failed: ") + e.what());
    stopDevice(d);
    out = &planner.output();
  }
  // Status at the planner rate while active, and at once when activity changes (a pose step may stop).
  if ((tick && (was_active || out->active)) || was_active != out->active) {
    PlannerStatusReport st;
    st.device_id = &id;
    st.mode = out->active ? (d.position_mode ? PlannerMode::kPosition : PlannerMode::kVelocity) : PlannerMode::kStopped;
    st.position_error = position_error;
    st.output = out;
    sink.status(st);
  }
  d.reported_active = out->active;
  if (id != config_.active_device) return;
  if (out->active) {
    PlannerSetpoint sp;
    sp.device_id = &id;
    sp.axis = out->axis;
    sp.omega = out->omega;
    sp.magnitude = planner.calibration().field_magnitude;
    sp.enable = true;
    sp.source_frame_stamp_ns = d.position_mode ? d.frame_stamp_ns : 0;
    sink.setpoint(sp);
    if (out->step_out_limited) sink.count("step_out_limited_ticks");
  } else if (send_disable_) {
    PlannerSetpoint sp;
    sp.device_id = &id;
    sp.enable = false;
    sink.setpoint(sp);
    send_disable_ = false;
  }
}

}  // namespace rotamag
