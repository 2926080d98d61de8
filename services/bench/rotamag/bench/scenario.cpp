#include "rotamag/bench/scenario.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <yaml-cpp/yaml.h>

namespace rotamag::bench {

namespace {

constexpr double kDeg = kPi / 180.0;

struct Ctx {
  std::string origin;
  [[noreturn]] void fail(const YAML::Node& n, const std::string& where, const std::string& what) const {
    std::ostringstream s;
    s << origin;
    if (n.IsDefined() && n.Mark().line >= 0) s << ":" << n.Mark().line + 1;
    s << ": " << where << ": " << what;
    throw ScenarioError(s.str());
  }
  void checkKeys(const YAML::Node& map, const std::string& where, const std::vector<std::string>& known) const {
    if (!map.IsMap()) fail(map, where, "must be a mapping");
    for (const auto& kv : map) {
      const std::string key = kv.first.as<std::string>();
      if (std::find(known.begin(), known.end(), key) == known.end()) {
        std::string list;
        for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
        fail(kv.first, where, "unknown key '" + key + "' (known: " + list + ")");
      }
    }
  }
  double number(const YAML::Node& n, const std::string& where) const {
    double v = 0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, where, "must be a number");
    }
    if (!std::isfinite(v)) fail(n, where, "must be finite");
    return v;
  }
  double positive(const YAML::Node& n, const std::string& where, bool allow_zero) const {
    const double v = number(n, where);
    if (allow_zero ? v < 0 : v <= 0) fail(n, where, allow_zero ? "must be >= 0" : "must be > 0");
    return v;
  }
};

Vec3 parseVelocity(const Ctx& ctx, const YAML::Node& n, const std::string& where) {
  if (n.IsSequence()) {
    if (n.size() != 3) ctx.fail(n, where, "a vector needs 3 components [vx, vy, vz] in m/s");
    return Vec3(ctx.number(n[0], where + "[0]"), ctx.number(n[1], where + "[1]"), ctx.number(n[2], where + "[2]"));
  }
  if (n.IsMap()) {
    ctx.checkKeys(n, where, {"speed", "elevation_deg", "azimuth_deg"});
    if (!n["speed"]) ctx.fail(n, where, "missing 'speed' (m/s)");
    const double speed = ctx.positive(n["speed"], where + ".speed", true);
    const double el = n["elevation_deg"] ? ctx.number(n["elevation_deg"], where + ".elevation_deg") : 0.0;
    const double az = n["azimuth_deg"] ? ctx.number(n["azimuth_deg"], where + ".azimuth_deg") : 0.0;
    if (std::abs(el) > 90) ctx.fail(n["elevation_deg"], where + ".elevation_deg", "must be within [-90, 90]");
    return speed * directionFromAngles(el * kDeg, az * kDeg);
  }
  ctx.fail(n, where, "must be [vx, vy, vz] (m/s) or {speed, elevation_deg, azimuth_deg}");
}

// Closed-loop path: [{position_mm: [x, y, z], speed_mm_s: v}, ...], offsets from the segment's start position.
std::vector<PathPoint> parsePath(const Ctx& ctx, const YAML::Node& n, const std::string& where, double distance_scale) {
  if (!n.IsSequence() || n.size() == 0) ctx.fail(n, where, "must be a non-empty list of {position_mm: [x, y, z], speed_mm_s: v}");
  std::vector<PathPoint> out;
  for (size_t k = 0; k < n.size(); ++k) {
    const std::string w = where + "[" + std::to_string(k) + "]";
    const YAML::Node p = n[k];
    ctx.checkKeys(p, w, {"position_mm", "speed_mm_s"});
    if (!p["position_mm"]) ctx.fail(p, w, "missing 'position_mm' ([x, y, z] in mm from the device's position at the segment start)");
    if (!p["speed_mm_s"]) ctx.fail(p, w, "missing 'speed_mm_s' (speed along the leg that ends here, mm/s)");
    const YAML::Node pos = p["position_mm"];
    if (!pos.IsSequence() || pos.size() != 3) ctx.fail(pos, w + ".position_mm", "needs 3 components [x, y, z] in mm");
    PathPoint pt;
    for (int c = 0; c < 3; ++c) pt.offset[c] = ctx.number(pos[c], w + ".position_mm") * 1e-3 * distance_scale;
    pt.speed = ctx.positive(p["speed_mm_s"], w + ".speed_mm_s", false) * 1e-3;
    out.push_back(pt);
  }
  return out;
}

double pathDuration(const std::vector<PathPoint>& path) {
  double t = 0;
  Vec3 from = Vec3::Zero();
  for (const auto& p : path) {
    t += (p.offset - from).norm() / p.speed;
    from = p.offset;
  }
  return t;
}

}  // namespace

bool Segment::straightPath() const {
  if (!closed || hold || path.empty()) return false;
  const Vec3 d = pathDirection();
  Vec3 from = Vec3::Zero();
  for (const auto& p : path) {
    const Vec3 leg = p.offset - from;
    if (leg.norm() > 1e-12 && (leg.normalized() - d).norm() > 1e-6) return false;
    from = p.offset;
  }
  return d.norm() > 0;
}

Vec3 Segment::pathDirection() const {
  Vec3 from = Vec3::Zero();
  for (const auto& p : path) {
    if ((p.offset - from).norm() > 1e-12) return (p.offset - from).normalized();
    from = p.offset;
  }
  return Vec3::Zero();
}

bool Scenario::hasClosedLoop() const {
  for (const auto& s : segments) {
    if (s.closed) return true;
  }
  return false;
}

double Scenario::openLoopEnd() const {
  double t = 0;
  for (const auto& s : segments) {
    if (!s.closed) t = s.end();
  }
  return t;
}

Vec3 directionFromAngles(double elevation, double azimuth) {
  return Vec3(std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
}

int Scenario::segmentAt(double t) const {
  for (size_t i = 0; i < segments.size(); ++i) {
    if (t < segments[i].end()) return static_cast<int>(i);
  }
  return segments.empty() ? 0 : static_cast<int>(segments.size()) - 1;
}

Vec3 Scenario::finalVelocity(int i) const {
  if (i < 0 || segments.empty()) return Vec3::Zero();
  const Segment& s = segments[static_cast<size_t>(i)];
  if (s.closed) return Vec3::Zero();  // the follower ends at rest on its last waypoint
  if (!s.turn) return s.velocity;
  const double speed = s.velocity.norm();
  const double el0 = std::atan2(s.velocity.z(), std::hypot(s.velocity.x(), s.velocity.y()));
  return speed * directionFromAngles(s.turn->to_elevation.value_or(el0), s.turn->to_azimuth);
}

Vec3 Scenario::velocityAt(double t) const {
  if (segments.empty()) return Vec3::Zero();
  const int i = segmentAt(t);
  const Segment& s = segments[static_cast<size_t>(i)];
  if (s.closed) return Vec3::Zero();
  const double local = std::clamp(t - s.start, 0.0, s.duration);
  if (local < s.ramp) {
    const Vec3 from = finalVelocity(i - 1);
    double f = local / s.ramp;
    if (s.ramp_steps > 0) f = std::floor(f * s.ramp_steps) / s.ramp_steps;  // staircase, seed fig.6b
    return from + f * (s.velocity - from);
  }
  if (!s.turn) return s.velocity;
  // Constant speed, direction swept linearly in azimuth (and elevation) about the vertical: seed fig.8 U-turn.
  const double f = s.turn->duration > 0 ? std::clamp((local - s.ramp) / s.turn->duration, 0.0, 1.0) : 1.0;
  const double speed = s.velocity.norm();
  const double el0 = std::atan2(s.velocity.z(), std::hypot(s.velocity.x(), s.velocity.y()));
  const double az0 = std::atan2(s.velocity.y(), s.velocity.x());
  const double el1 = s.turn->to_elevation.value_or(el0);
  return speed * directionFromAngles(el0 + f * (el1 - el0), az0 + f * (s.turn->to_azimuth - az0));
}

namespace {

Scenario parseScenarioText(const std::string& yaml_text, const std::string& origin, double duration_scale) {
  Ctx ctx{origin};
  if (!(duration_scale > 0) || !std::isfinite(duration_scale)) {
    throw ScenarioError(origin + ": duration scale must be > 0 (ROTAMAG_SCENARIO_SCALE / --duration-scale)");
  }
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(origin + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
  ctx.checkKeys(root, "top level", {"name", "description", "device", "rate_hz", "match_timeout", "enable_drive",
                                    "goal_tolerance_um", "pose_timeout", "segments"});
  Scenario sc;
  sc.duration_scale = duration_scale;
  if (root["name"]) sc.name = root["name"].as<std::string>();
  if (root["description"]) sc.description = root["description"].as<std::string>();
  if (root["device"]) sc.device_id = root["device"].as<std::string>();
  if (sc.device_id.empty() || sc.device_id.size() > 32) ctx.fail(root["device"], "device", "must be 1..32 characters");
  if (root["rate_hz"]) sc.rate_hz = ctx.positive(root["rate_hz"], "rate_hz", false);
  if (root["match_timeout"]) sc.match_timeout = ctx.positive(root["match_timeout"], "match_timeout", false);
  if (root["enable_drive"]) sc.enable_drive = root["enable_drive"].as<bool>();
  if (root["goal_tolerance_um"]) sc.goal_tolerance = ctx.positive(root["goal_tolerance_um"], "goal_tolerance_um", false) * 1e-6;
  if (root["pose_timeout"]) sc.pose_timeout = ctx.positive(root["pose_timeout"], "pose_timeout", false);
  const YAML::Node segs = root["segments"];
  if (!segs || !segs.IsSequence() || segs.size() == 0) ctx.fail(root, "segments", "must be a non-empty list");

  double t = 0;
  for (size_t i = 0; i < segs.size(); ++i) {
    const YAML::Node n = segs[i];
    const std::string where = "segments[" + std::to_string(i) + "]";
    ctx.checkKeys(n, where, {"name", "duration", "velocity", "ramp", "ramp_steps", "turn", "report", "expect", "figure",
                             "path", "hold", "margin", "recentre"});
    Segment s;
    s.name = n["name"] ? n["name"].as<std::string>() : "segment " + std::to_string(i + 1);
    if (n["figure"]) s.figure = n["figure"].as<std::string>();
    const int kinds = (n["velocity"] ? 1 : 0) + (n["path"] ? 1 : 0) + (n["hold"] ? 1 : 0) + (n["recentre"] ? 1 : 0);
    if (kinds > 1) ctx.fail(n, where, "give one of 'velocity' (open loop), 'path', 'hold' or 'recentre' (closed loop)");
    if (n["hold"]) {
      try {
        s.hold = n["hold"].as<bool>();
      } catch (const YAML::Exception&) {
        ctx.fail(n["hold"], where + ".hold", "must be true or false");
      }
      if (!s.hold) ctx.fail(n["hold"], where + ".hold", "must be true (leave it out for an open-loop segment)");
    }
    s.recentre = static_cast<bool>(n["recentre"]);
    s.closed = s.hold || n["path"] || s.recentre;
    if (s.closed) {
      for (const char* k : {"ramp", "ramp_steps", "turn"}) {
        if (n[k]) ctx.fail(n[k], where + "." + k, "applies to open-loop (velocity) segments only");
      }
      if (s.recentre) {
        // {position_mm, speed_mm_s}: the point relative to the scenario's start position. How far it is depends
        // on the drift, so the segment needs a duration; it is not a figure, so not in the table by default.
        const YAML::Node rn = n["recentre"];
        if (!rn.IsMap()) ctx.fail(rn, where + ".recentre", "must be {position_mm: [x, y, z], speed_mm_s: v}");
        ctx.checkKeys(rn, where + ".recentre", {"position_mm", "speed_mm_s"});
        YAML::Node point, list;
        for (const char* k : {"position_mm", "speed_mm_s"}) {
          if (rn[k]) point[k] = rn[k];
        }
        list.push_back(point);
        s.path = parsePath(ctx, list, where + ".recentre", duration_scale);
        if (!n["duration"]) ctx.fail(n, where, "a recentre needs 'duration' (s): its distance is known only in flight");
        if (n["margin"]) ctx.fail(n["margin"], where + ".margin", "applies to paths; a recentre's 'duration' is all it gets");
        s.report = false;
      } else if (!s.hold) {
        s.path = parsePath(ctx, n["path"], where + ".path", duration_scale);
        s.expected_duration = pathDuration(s.path);
      }
      const double margin = n["margin"] ? ctx.positive(n["margin"], where + ".margin", true) * duration_scale : 5.0 * duration_scale;
      if (n["duration"]) {
        s.duration = ctx.positive(n["duration"], where + ".duration", false) * duration_scale;
        if (s.duration < s.expected_duration * (1 - 1e-9)) {
          ctx.fail(n["duration"], where + ".duration", "is shorter than the path's expected duration (" +
                                                           std::to_string(s.expected_duration) + " s)");
        }
      } else if (s.hold) {
        ctx.fail(n, where, "a hold needs 'duration' (s)");
      } else {
        s.duration = s.expected_duration + margin;  // reference acceleration, braking and settling
      }
    } else {
      if (n["margin"]) ctx.fail(n["margin"], where + ".margin", "applies to closed-loop paths only");
      if (!n["duration"]) ctx.fail(n, where, "missing 'duration' (s)");
      s.duration = ctx.positive(n["duration"], where + ".duration", false) * duration_scale;
      // No velocity: keep what the previous segment ended with.
      s.velocity = n["velocity"] ? parseVelocity(ctx, n["velocity"], where + ".velocity") : sc.finalVelocity(static_cast<int>(i) - 1);
    }
    if (n["ramp"]) s.ramp = ctx.positive(n["ramp"], where + ".ramp", true) * duration_scale;
    if (n["ramp_steps"]) {
      s.ramp_steps = n["ramp_steps"].as<int>();
      if (s.ramp_steps < 0) ctx.fail(n["ramp_steps"], where + ".ramp_steps", "must be >= 0");
    }
    if (s.ramp > s.duration) ctx.fail(n["ramp"], where + ".ramp", "is longer than the segment");
    if (const YAML::Node tn = n["turn"]) {
      ctx.checkKeys(tn, where + ".turn", {"to_azimuth_deg", "to_elevation_deg", "duration"});
      if (!tn["to_azimuth_deg"]) ctx.fail(tn, where + ".turn", "missing 'to_azimuth_deg'");
      Turn turn;
      turn.to_azimuth = ctx.number(tn["to_azimuth_deg"], where + ".turn.to_azimuth_deg") * kDeg;
      if (tn["to_elevation_deg"]) turn.to_elevation = ctx.number(tn["to_elevation_deg"], where + ".turn.to_elevation_deg") * kDeg;
      turn.duration = tn["duration"] ? ctx.positive(tn["duration"], where + ".turn.duration", false) * duration_scale
                                     : s.duration - s.ramp;
      if (s.ramp + turn.duration > s.duration * (1 + 1e-9)) ctx.fail(tn, where + ".turn", "ramp + turn duration exceed the segment");
      if (s.velocity.norm() == 0) ctx.fail(tn, where + ".turn", "a turn needs a non-zero velocity to turn");
      s.turn = turn;
    }
    if (n["report"]) s.report = n["report"].as<bool>();
    if (const YAML::Node e = n["expect"]) {
      if (s.recentre) ctx.fail(e, where + ".expect", "a recentre has no bounds (it is not a figure)");
      ctx.checkKeys(e, where + ".expect", {"speed_error", "direction_error_deg", "altitude_drift_um", "cross_track_um", "hold_error_um"});
      if (e["speed_error"]) s.expect.speed_error = ctx.positive(e["speed_error"], where + ".expect.speed_error", true);
      if (e["direction_error_deg"]) s.expect.direction_error_deg = ctx.positive(e["direction_error_deg"], where + ".expect.direction_error_deg", true);
      if (e["altitude_drift_um"]) s.expect.altitude_drift_um = ctx.positive(e["altitude_drift_um"], where + ".expect.altitude_drift_um", true);
      if (e["cross_track_um"]) {
        if (!s.closed || s.hold) ctx.fail(e["cross_track_um"], where + ".expect.cross_track_um", "applies to closed-loop paths only");
        s.expect.cross_track_um = ctx.positive(e["cross_track_um"], where + ".expect.cross_track_um", true);
      }
      if (e["hold_error_um"]) {
        if (!s.hold) ctx.fail(e["hold_error_um"], where + ".expect.hold_error_um", "applies to closed-loop holds only");
        s.expect.hold_error_um = ctx.positive(e["hold_error_um"], where + ".expect.hold_error_um", true);
      }
    }
    s.start = t;
    t += s.duration;
    sc.segments.push_back(s);
  }
  return sc;
}

}  // namespace

Scenario parseScenario(const std::string& yaml_text, const std::string& origin, double duration_scale) {
  // A value of the wrong shape (name: [..], hold: {..}) let yaml-cpp's own error out (found by tests/fuzz
  // scenario): origin:line: what.
  try {
    return parseScenarioText(yaml_text, origin, duration_scale);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(origin + (e.mark.is_null() ? "" : ":" + std::to_string(e.mark.line + 1)) + ": " + e.msg);
  }
}

Scenario loadScenario(const std::string& path, double duration_scale) {
  std::ifstream in(path);
  if (!in) throw ScenarioError(path + ": cannot open the scenario file");
  std::stringstream buf;
  buf << in.rdbuf();
  return parseScenario(buf.str(), path, duration_scale);
}

}  // namespace rotamag::bench
