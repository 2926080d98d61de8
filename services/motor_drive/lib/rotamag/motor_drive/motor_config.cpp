// deploy/config/motor_drive.yaml -> MotorDriveConfig. Every key is optional (defaults in motor_config.h);
// unknown keys, wrong types and out-of-range values are errors naming the file, line and key.
#include "rotamag/motor_drive/motor_config.h"

#include "rotamag/motor_drive/motor_allocator.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "rotamag/config/yaml_reader.h"

namespace rotamag::motor {
namespace {

void check(bool ok, const std::string& source, const std::string& key, const std::string& why) {
  if (!ok) throw ConfigError(source + ": " + key + ": " + why);
}

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

std::string vec(const Vec3& v) { return "[" + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + "]"; }

// Rest-to-rest time over distance d under speed v and acceleration a (trapezoid, or triangle if short).
double trapezoidTime(double d, double v, double a) {
  if (d <= v * v / a) return 2.0 * std::sqrt(d / a);
  return d / v + v / a;
}

}  // namespace

drive::DriveCoreConfig MotorDriveConfig::coreConfig() const {
  drive::DriveCoreConfig c;
  c.watchdog_timeout = watchdog_timeout;
  c.shutdown_ramp_time = shutdown_ramp_time;
  c.start_enabled = start_enabled;
  c.stream_horizon = stream_horizon;
  c.stream_period = stream_period;
  // Past the schedule: to the retract point (per axis at the arm's speed limit), orientation held, still spinning.
  for (int i = 0; i < 3; ++i) {
    drive::SafeMotion& m = c.safe_outputs.motion[kOutPosition + i];
    m.kind = drive::SafeMotion::Kind::kApproach;
    m.target = retract_position[i];
    m.speed = max_speed;
  }
  for (int i = 0; i < 4; ++i) c.safe_outputs.motion[kOutOrientation + i].kind = drive::SafeMotion::Kind::kHold;
  c.safe_outputs.motion[kOutSpin].kind = drive::SafeMotion::Kind::kContinueRate;
  return c;
}

double deviceClearance(const MotorDriveConfig& c, const Vec3& p) {
  const Vec3 nearest = p.cwiseMax(c.device_workspace_min).cwiseMin(c.device_workspace_max);
  return (p - nearest).norm();
}

double worstCaseRetractTime(const MotorDriveConfig& c) {
  // Moving at full speed away from the retract point first has to stop (v^2 / 2a), then come back.
  double far = 0;
  for (int k = 0; k < 8; ++k) {
    const Vec3 corner((k & 1) ? c.workspace_max.x() : c.workspace_min.x(), (k & 2) ? c.workspace_max.y() : c.workspace_min.y(),
                      (k & 4) ? c.workspace_max.z() : c.workspace_min.z());
    far = std::max(far, (corner - c.retract_position).norm());
  }
  const double v = c.max_speed, a = c.max_acceleration;
  const double pose = v / a + trapezoidTime(far + v * v / (2 * a), v, a);
  const double brake_on_the_way = c.max_spin_rate / c.max_spin_acceleration;
  const double brake_at_the_point = c.retract_spin_rate / c.max_spin_acceleration;
  return std::max(pose, brake_on_the_way) + brake_at_the_point;
}

void validate(const MotorDriveConfig& c, const std::string& src) {
  check(c.port == "sim" || c.port == "canopen", src, "port", "must be sim or canopen (got '" + c.port + "')");
  check(std::isfinite(c.rate_hz) && c.rate_hz >= 10 && c.rate_hz <= 20000, src, "rate_hz",
        "must be in [10, 20000] Hz (got " + num(c.rate_hz) + ")");
  check(std::isfinite(c.status_rate_hz) && c.status_rate_hz > 0 && c.status_rate_hz <= c.rate_hz, src,
        "status_rate_hz", "must be in (0, rate_hz] (got " + num(c.status_rate_hz) + ")");
  check(std::isfinite(c.watchdog_timeout) && c.watchdog_timeout > 2.0 / c.rate_hz && c.watchdog_timeout <= 60, src,
        "watchdog_timeout", "must be in (2 loop periods, 60] s (got " + num(c.watchdog_timeout) + ")");
  auto positive = [&](double v, const char* key) {
    check(std::isfinite(v) && v > 0, src, key, "must be finite and > 0 (got " + num(v) + ")");
  };
  positive(c.max_spin_rate, "limits.max_spin_rate");
  positive(c.stream_period, "stream.period");
  {
    const double per_loop = c.stream_period * c.rate_hz;
    check(std::abs(per_loop - std::round(per_loop)) < 1e-6 && std::round(per_loop) >= 1, src, "stream.period",
          "must be a whole number of loop periods (got " + num(c.stream_period) + " s at " + num(c.rate_hz) + " Hz)");
    check(std::isfinite(c.stream_horizon) && c.stream_horizon >= 0 && c.stream_horizon / c.stream_period <= 255.0 &&
              (c.stream_horizon == 0 || c.stream_horizon / c.stream_period >= 2.0),
          src, "stream.horizon",
          "must be 0 (off) or 2..255 stream periods (got " + num(c.stream_horizon) + " s)");
  }
  positive(c.max_spin_acceleration, "limits.max_spin_acceleration");
  positive(c.max_speed, "limits.max_speed");
  positive(c.max_acceleration, "limits.max_acceleration");
  positive(c.max_axis_rate, "limits.max_axis_rate");
  check(c.max_speed <= 2.0, src, "limits.max_speed", "must be <= 2 m/s (got " + num(c.max_speed) + "; units are m/s)");
  positive(c.min_clearance, "workspace.min_clearance");
  auto unit = [&](const Vec3& v, const char* key) {
    check(v.allFinite() && v.norm() > 1e-9, src, key, "must be a non-zero direction (got " + vec(v) + ")");
  };
  unit(c.holder_spin_axis, "magnet.spin_axis");
  unit(c.holder_moment_direction, "magnet.moment_direction");
  unit(c.initial_rotation_axis, "retract.rotation_axis");
  unit(c.law_device_direction, "speed_law.device_direction");
  {
    const Vec3 s = c.holder_spin_axis.normalized(), m = c.holder_moment_direction.normalized();
    check(std::abs(s.dot(m)) < std::cos(10.0 * kPi / 180.0), src, "magnet.moment_direction",
          "must be at least 10 deg off magnet.spin_axis (a moment along the spin axis does not rotate)");
  }
  for (int i = 0; i < 3; ++i) {
    check(std::isfinite(c.workspace_min[i]) && std::isfinite(c.workspace_max[i]) && c.workspace_min[i] < c.workspace_max[i],
          src, "workspace.min/max", "must be finite with min < max on every axis");
    check(std::isfinite(c.device_workspace_min[i]) && std::isfinite(c.device_workspace_max[i]) &&
              c.device_workspace_min[i] <= c.device_workspace_max[i],
          src, "workspace.device_min/device_max", "must be finite with min <= max on every axis");
  }
  const Vec3& r = c.retract_position;
  check(r.allFinite() && (r.array() >= c.workspace_min.array()).all() && (r.array() <= c.workspace_max.array()).all(), src,
        "retract.position", "must lie inside the workspace box (got " + vec(r) + ")");
  check(deviceClearance(c, r) >= c.min_clearance, src, "retract.position",
        "is " + num(deviceClearance(c, r)) + " m from the device workspace (min_clearance " + num(c.min_clearance) + ")");
  {  // the canopen section, checked whichever port is chosen (a bad value is an error even while unused)
    check(!c.can_interface.empty() && c.can_interface.size() < 16, src, "canopen.interface",
          "must be a network interface name of 1..15 characters (got '" + c.can_interface + "')");
    check(c.arm == "none", src, "canopen.arm", "must be none (a fixed mount: the only arm of this build; got '" + c.arm + "')");
    const std::string why = cia402ConfigError(c.canopen);  // "<key>: <reason>"
    if (!why.empty()) throw ConfigError(src + ": canopen." + why);
    check(c.canopen.feedback_timeout >= 2.0 / c.rate_hz, src, "canopen.feedback_timeout",
          "must be >= 2 loop periods (one TPDO1 per cycle; got " + num(c.canopen.feedback_timeout) + " s)");
    check(c.canopen.quick_stop_deceleration >= c.max_spin_acceleration, src, "canopen.quick_stop_deceleration",
          "must be >= limits.max_spin_acceleration (a quick stop is no softer than a normal stop; got " +
              num(c.canopen.quick_stop_deceleration) + ")");
    check(c.canopen.mode != kModeProfileVelocity || c.canopen.profile_acceleration >= c.max_spin_acceleration, src,
          "canopen.profile_acceleration",
          "must be >= limits.max_spin_acceleration in pv (the drive's ramp would lag the command into a following error)");
  }
  check(std::isfinite(c.retract_spin_rate) && c.retract_spin_rate >= 0 && c.retract_spin_rate <= c.max_spin_rate, src,
        "retract.spin_rate", "must be in [0, limits.max_spin_rate = " + num(c.max_spin_rate) + "] rad/s (got " +
            num(c.retract_spin_rate) + ")");
  positive(c.shutdown_ramp_time, "shutdown_ramp_time");
  const double worst = worstCaseRetractTime(c);
  check(c.shutdown_ramp_time >= worst, src, "shutdown_ramp_time",
        "must cover the worst-case retract under the limits (" + num(worst) + " s; got " + num(c.shutdown_ramp_time) + ")");
}

MotorDriveConfig loadMotorDriveConfig(const std::string& path) {
  const YAML::Node root = loadYamlFile(path);
  MotorDriveConfig c;
  if (root.IsNull()) {
    validate(c, path);
    return c;
  }
  const YamlReader r(path);
  if (!root.IsMap()) r.fail(root, "(top level)", "must be a map of keys");
  r.onlyKeys(root, "",
             {"port", "rate_hz", "status_rate_hz", "watchdog_timeout", "shutdown_ramp_time", "start_enabled", "magnet",
              "limits", "workspace", "retract", "speed_law", "stream", "canopen"});
  c.port = r.string(root, "", "port", c.port);
  c.rate_hz = r.number(root, "", "rate_hz", c.rate_hz);
  c.status_rate_hz = r.number(root, "", "status_rate_hz", c.status_rate_hz);
  c.watchdog_timeout = r.number(root, "", "watchdog_timeout", c.watchdog_timeout);
  c.shutdown_ramp_time = r.number(root, "", "shutdown_ramp_time", c.shutdown_ramp_time);
  c.start_enabled = r.boolean(root, "", "start_enabled", c.start_enabled);
  if (r.has(root, "magnet")) {
    const YAML::Node n = root["magnet"];
    r.onlyKeys(n, "magnet", {"spin_axis", "moment_direction"});
    c.holder_spin_axis = r.vec3(n, "magnet", "spin_axis", c.holder_spin_axis);
    c.holder_moment_direction = r.vec3(n, "magnet", "moment_direction", c.holder_moment_direction);
  }
  if (r.has(root, "limits")) {
    const YAML::Node n = root["limits"];
    const char* k = "limits";
    r.onlyKeys(n, k, {"max_spin_rate", "max_spin_acceleration", "max_speed", "max_acceleration", "max_axis_rate"});
    c.max_spin_rate = r.number(n, k, "max_spin_rate", c.max_spin_rate);
    c.max_spin_acceleration = r.number(n, k, "max_spin_acceleration", c.max_spin_acceleration);
    c.max_speed = r.number(n, k, "max_speed", c.max_speed);
    c.max_acceleration = r.number(n, k, "max_acceleration", c.max_acceleration);
    c.max_axis_rate = r.number(n, k, "max_axis_rate", c.max_axis_rate);
  }
  if (r.has(root, "workspace")) {
    const YAML::Node n = root["workspace"];
    const char* k = "workspace";
    r.onlyKeys(n, k, {"min", "max", "device_min", "device_max", "min_clearance"});
    c.workspace_min = r.vec3(n, k, "min", c.workspace_min);
    c.workspace_max = r.vec3(n, k, "max", c.workspace_max);
    c.device_workspace_min = r.vec3(n, k, "device_min", c.device_workspace_min);
    c.device_workspace_max = r.vec3(n, k, "device_max", c.device_workspace_max);
    c.min_clearance = r.number(n, k, "min_clearance", c.min_clearance);
  }
  // Unset: as fast as the motor may spin (the farther above step-out, the smaller the mean force, ch.4 eq 22).
  c.retract_spin_rate = c.max_spin_rate;
  if (r.has(root, "retract")) {
    const YAML::Node n = root["retract"];
    r.onlyKeys(n, "retract", {"position", "rotation_axis", "spin_rate"});
    c.retract_position = r.vec3(n, "retract", "position", c.retract_position);
    c.initial_rotation_axis = r.vec3(n, "retract", "rotation_axis", c.initial_rotation_axis);
    c.retract_spin_rate = r.number(n, "retract", "spin_rate", c.retract_spin_rate);
  }
  if (r.has(root, "stream")) {
    const YAML::Node n = root["stream"];
    r.onlyKeys(n, "stream", {"horizon", "period"});
    c.stream_horizon = r.number(n, "stream", "horizon", c.stream_horizon);
    c.stream_period = r.number(n, "stream", "period", c.stream_period);
  }
  if (r.has(root, "speed_law")) {
    const YAML::Node n = root["speed_law"];
    r.onlyKeys(n, "speed_law", {"device_direction"});
    c.law_device_direction = r.vec3(n, "speed_law", "device_direction", c.law_device_direction);
  }
  if (r.has(root, "canopen")) {
    const YAML::Node n = root["canopen"];
    const char* k = "canopen";
    r.onlyKeys(n, k,
               {"interface", "node_id", "mode", "configure_pdos", "encoder_counts_per_rev", "encoder_offset",
                "velocity_units_per_count", "following_error_window", "following_error_time", "feedback_timeout",
                "heartbeat_period", "heartbeat_timeout", "enable_timeout", "sdo_timeout", "quick_stop_deceleration",
                "profile_acceleration", "arm"});
    Cia402Config& a = c.canopen;
    c.can_interface = r.string(n, k, "interface", c.can_interface);
    a.node_id = r.integer(n, k, "node_id", a.node_id, 1, 127);
    const std::string mode = r.string(n, k, "mode", a.mode == kModeProfileVelocity ? "pv" : "csv");
    if (mode == "csv") {
      a.mode = kModeCyclicSynchronousVelocity;
    } else if (mode == "pv") {
      a.mode = kModeProfileVelocity;
    } else {
      r.fail(n["mode"], "canopen.mode", "must be csv (cyclic synchronous velocity) or pv (profile velocity), got '" + mode + "'");
    }
    a.configure_pdos = r.boolean(n, k, "configure_pdos", a.configure_pdos);
    a.counts_per_rev = r.number(n, k, "encoder_counts_per_rev", a.counts_per_rev);
    a.encoder_offset = r.number(n, k, "encoder_offset", a.encoder_offset);
    a.velocity_units_per_count = r.number(n, k, "velocity_units_per_count", a.velocity_units_per_count);
    a.following_error_window = r.number(n, k, "following_error_window", a.following_error_window);
    a.following_error_time = r.number(n, k, "following_error_time", a.following_error_time);
    a.feedback_timeout = r.number(n, k, "feedback_timeout", a.feedback_timeout);
    a.heartbeat_period = r.number(n, k, "heartbeat_period", a.heartbeat_period);
    a.heartbeat_timeout = r.number(n, k, "heartbeat_timeout", a.heartbeat_timeout);
    a.enable_timeout = r.number(n, k, "enable_timeout", a.enable_timeout);
    a.sdo_timeout = r.number(n, k, "sdo_timeout", a.sdo_timeout);
    a.quick_stop_deceleration = r.number(n, k, "quick_stop_deceleration", a.quick_stop_deceleration);
    a.profile_acceleration = r.number(n, k, "profile_acceleration", a.profile_acceleration);
    c.arm = r.string(n, k, "arm", c.arm);
  }
  validate(c, path);
  return c;
}

}  // namespace rotamag::motor
