#include "rotamag/bench/magnet_scenario.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <set>

#include "rotamag/config/yaml_reader.h"

namespace rotamag::bench {

namespace {

constexpr double kMm = 1e-3;

// Every ConfigError of the shared reader becomes a MagnetScenarioError (same "file:line: key: why" text).
struct Reader {
  YamlReader r;
  [[noreturn]] void fail(const YAML::Node& at, const std::string& key, const std::string& why) const { r.fail(at, key, why); }

  Vec3 unitOrZero(const YAML::Node& map, const std::string& ctx, const char* key) const {
    if (!r.has(map, key)) return Vec3::Zero();
    const Vec3 v = r.vec3(map[key], YamlReader::join(ctx, key));
    if (v.norm() < 1e-12) fail(map[key], YamlReader::join(ctx, key), "must not be the zero vector");
    return v.normalized();
  }
  Vec3 mm(const YAML::Node& n, const std::string& key) const { return r.vec3(n, key) * kMm; }
};

MagnetTaskSpec parseTask(const Reader& rd, const YAML::Node& n, const std::string& ctx) {
  const YamlReader& r = rd.r;
  r.onlyKeys(n, ctx, {"placement", "field_axis", "direction", "path_mm", "offset_mm", "trajectory", "actuator_axis",
                      "distance_mm", "spin_rate", "profile", "allow_step_out"});
  MagnetTaskSpec t;
  const std::string placement = r.requiredNonEmptyString(n, ctx, "placement");
  if (placement == "relative") {
    t.placement = MagnetPlacementKind::kRelative;
  } else if (placement == "trajectory") {
    t.placement = MagnetPlacementKind::kTrajectory;
  } else if (placement == "fixed_axis") {
    t.placement = MagnetPlacementKind::kFixedAxis;
  } else {
    rd.fail(n["placement"], YamlReader::join(ctx, "placement"),
            "unknown placement '" + placement + "' (relative, trajectory, fixed_axis)");
  }
  t.field_axis = rd.unitOrZero(n, ctx, "field_axis");
  t.direction = rd.unitOrZero(n, ctx, "direction");
  if (r.has(n, "path_mm")) {
    const YAML::Node p = n["path_mm"];
    const std::string k = YamlReader::join(ctx, "path_mm");
    if (!p.IsSequence() || p.size() < 2) rd.fail(p, k, "must be a list of at least 2 points [x, y, z] (mm from the device's start)");
    for (std::size_t i = 0; i < p.size(); ++i) t.path.push_back(rd.mm(p[i], k + "[" + std::to_string(i) + "]"));
  }
  if (t.field_axis.isZero(0) && t.direction.isZero(0) && t.path.empty())
    rd.fail(n, ctx, "give a field_axis, a direction or a path_mm (the planner needs the motion or the axis)");
  const std::string s_place = YamlReader::join(ctx, "placement");
  switch (t.placement) {
    case MagnetPlacementKind::kRelative: {
      const YAML::Node o = r.require(n, ctx, "offset_mm");
      t.offset = rd.mm(o, YamlReader::join(ctx, "offset_mm"));
      if (t.offset.norm() < 1e-6) rd.fail(o, YamlReader::join(ctx, "offset_mm"), "must not be zero (p, the device relative to the magnet)");
      break;
    }
    case MagnetPlacementKind::kTrajectory: {
      const YAML::Node tr = r.require(n, ctx, "trajectory");
      const std::string k = YamlReader::join(ctx, "trajectory");
      if (!tr.IsSequence() || tr.size() == 0) rd.fail(tr, k, "must be a non-empty list of {position_mm, speed_mm_s}");
      for (std::size_t i = 0; i < tr.size(); ++i) {
        const std::string ki = k + "[" + std::to_string(i) + "]";
        r.onlyKeys(tr[i], ki, {"position_mm", "speed_mm_s"});
        MagnetWaypointSpec w;
        w.offset = rd.mm(r.require(tr[i], ki, "position_mm"), ki + ".position_mm");
        if (i == 0) {
          w.speed = r.number(tr[i], ki, "speed_mm_s", 0.0, 0.0) * kMm;
        } else {
          w.speed = r.requiredPositive(tr[i], ki, "speed_mm_s") * kMm;
        }
        t.trajectory.push_back(w);
      }
      break;
    }
    case MagnetPlacementKind::kFixedAxis:
      t.actuator_axis = rd.unitOrZero(n, ctx, "actuator_axis");
      if (t.actuator_axis.isZero(0)) rd.fail(n, YamlReader::join(ctx, "actuator_axis"), "required for placement fixed_axis");
      t.distance = r.requiredPositive(n, ctx, "distance_mm") * kMm;
      break;
  }
  if (t.placement != MagnetPlacementKind::kRelative && r.has(n, "offset_mm"))
    rd.fail(n["offset_mm"], YamlReader::join(ctx, "offset_mm"), "only for placement relative (" + s_place + " is " + placement + ")");
  if (t.placement != MagnetPlacementKind::kTrajectory && r.has(n, "trajectory"))
    rd.fail(n["trajectory"], YamlReader::join(ctx, "trajectory"), "only for placement trajectory");
  if (t.placement != MagnetPlacementKind::kFixedAxis && (r.has(n, "actuator_axis") || r.has(n, "distance_mm")))
    rd.fail(n, ctx, "actuator_axis and distance_mm are only for placement fixed_axis");
  t.spin_rate = r.requiredPositive(n, ctx, "spin_rate");
  const std::string profile = r.string(n, ctx, "profile", "constant");
  if (profile == "constant") {
    t.profile = MagnetSpinProfile::kConstant;
  } else if (profile == "lateral_law") {
    t.profile = MagnetSpinProfile::kLateralLaw;
  } else if (profile == "lateral_search") {
    t.profile = MagnetSpinProfile::kLateralSearch;
  } else {
    rd.fail(n["profile"], YamlReader::join(ctx, "profile"), "unknown profile '" + profile + "' (constant, lateral_law, lateral_search)");
  }
  t.allow_step_out = r.boolean(n, ctx, "allow_step_out", false);
  return t;
}

MagnetExpect parseExpect(const Reader& rd, const YAML::Node& n, const std::string& ctx) {
  const YamlReader& r = rd.r;
  r.onlyKeys(n, ctx, {"axis_error_deg", "perpendicular_deg", "min_speed_mm_s", "speed_vs", "speed_tolerance",
                      "attraction_vs", "attraction_ratio", "end_within_mm"});
  MagnetExpect e;
  if (r.has(n, "axis_error_deg")) e.axis_error_deg = r.requiredPositive(n, ctx, "axis_error_deg");
  if (r.has(n, "perpendicular_deg")) e.perpendicular_deg = r.requiredPositive(n, ctx, "perpendicular_deg");
  if (r.has(n, "min_speed_mm_s")) e.min_speed = r.requiredPositive(n, ctx, "min_speed_mm_s") * kMm;
  if (r.has(n, "end_within_mm")) e.end_within = r.requiredPositive(n, ctx, "end_within_mm") * kMm;
  e.speed_vs = r.string(n, ctx, "speed_vs", "");
  e.speed_tolerance = r.number(n, ctx, "speed_tolerance", 0.3, 0.0, 10.0);
  e.attraction_vs = r.string(n, ctx, "attraction_vs", "");
  e.attraction_ratio = r.number(n, ctx, "attraction_ratio", 0.5, 0.0, 10.0);
  if (r.has(n, "speed_tolerance") && e.speed_vs.empty()) rd.fail(n["speed_tolerance"], YamlReader::join(ctx, "speed_tolerance"), "needs speed_vs");
  if (r.has(n, "attraction_ratio") && e.attraction_vs.empty())
    rd.fail(n["attraction_ratio"], YamlReader::join(ctx, "attraction_ratio"), "needs attraction_vs");
  return e;
}

}  // namespace

int MagnetScenario::segmentAt(double t) const {
  for (std::size_t i = 0; i < segments.size(); ++i)
    if (t < segments[i].end()) return static_cast<int>(i);
  return static_cast<int>(segments.size()) - 1;
}

const MagnetRowSpec* MagnetScenario::findRow(const std::string& name) const {
  for (const auto& s : segments)
    for (const auto& r : s.rows)
      if (r.name == name) return &r;
  return nullptr;
}

MagnetScenario parseMagnetScenario(const std::string& yaml_text, const std::string& origin) {
  try {
    Reader rd{YamlReader(origin)};
    const YamlReader& r = rd.r;
    YAML::Node root;
    try {
      root = YAML::Load(yaml_text);
    } catch (const YAML::Exception& e) {
      throw MagnetScenarioError(origin + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax: " + e.msg);
    }
    r.requireMap(root, "");
    r.onlyKeys(root, "", {"name", "description", "device", "match_timeout", "pose_timeout", "segments"});
    MagnetScenario sc;
    sc.name = r.string(root, "", "name", "magnet bench");
    sc.description = r.string(root, "", "description", "");
    sc.device_id = r.string(root, "", "device", sc.device_id);
    if (sc.device_id.empty()) rd.fail(root["device"], "device", "must not be empty");
    sc.match_timeout = r.positive(root, "", "match_timeout", sc.match_timeout);
    sc.pose_timeout = r.positive(root, "", "pose_timeout", sc.pose_timeout);
    const YAML::Node segs = r.require(root, "", "segments");
    if (!segs.IsSequence() || segs.size() == 0) rd.fail(segs, "segments", "must be a non-empty list");
    std::set<std::string> row_names;
    double t = 0;
    for (std::size_t i = 0; i < segs.size(); ++i) {
      const std::string ctx = "segments[" + std::to_string(i) + "]";
      const YAML::Node n = segs[i];
      r.onlyKeys(n, ctx, {"name", "figure", "device", "requires", "task", "cancel", "duration", "rows"});
      MagnetSegment s;
      s.name = r.requiredNonEmptyString(n, ctx, "name");
      s.figure = r.string(n, ctx, "figure", "");
      s.device_id = r.string(n, ctx, "device", sc.device_id);
      if (r.has(n, "requires")) {
        const YAML::Node q = n["requires"];
        const std::string k = ctx + ".requires";
        r.onlyKeys(q, k, {"device", "plant_key"});
        s.requires_.device = r.string(q, k, "device", "");
        s.requires_.plant_key = r.string(q, k, "plant_key", "");
      }
      s.cancel = r.boolean(n, ctx, "cancel", false);
      if (s.cancel == r.has(n, "task")) rd.fail(n, ctx, "give either a task or cancel: true");
      if (!s.cancel) s.task = parseTask(rd, n["task"], ctx + ".task");
      s.duration = r.requiredPositive(n, ctx, "duration");
      if (r.has(n, "rows")) {
        const YAML::Node rows = n["rows"];
        if (!rows.IsSequence() || rows.size() == 0) rd.fail(rows, ctx + ".rows", "must be a non-empty list of {name, window, expect}");
        for (std::size_t k = 0; k < rows.size(); ++k) {
          const std::string rc = ctx + ".rows[" + std::to_string(k) + "]";
          r.onlyKeys(rows[k], rc, {"name", "window", "expect"});
          MagnetRowSpec row;
          row.name = r.requiredNonEmptyString(rows[k], rc, "name");
          if (!row_names.insert(row.name).second) rd.fail(rows[k]["name"], rc + ".name", "row '" + row.name + "' is named twice");
          const std::vector<double> w = r.requiredNumbers(rows[k], rc, "window", 2);
          row.from = w[0], row.to = w[1];
          if (!(row.from >= 0 && row.to > row.from + 1e-9 && row.to <= s.duration + 1e-9))
            rd.fail(rows[k]["window"], rc + ".window", "must be [from, to] seconds with 0 <= from < to <= the segment's duration");
          if (r.has(rows[k], "expect")) row.expect = parseExpect(rd, rows[k]["expect"], rc + ".expect");
          s.rows.push_back(row);
        }
      }
      s.start = t;
      t += s.duration;
      sc.segments.push_back(std::move(s));
    }
    // A bound against another row names a row that exists and is measured before it is needed (any order is fine
    // for the table, but a misspelt name must not silently skip the check).
    for (std::size_t i = 0; i < sc.segments.size(); ++i)
      for (std::size_t k = 0; k < sc.segments[i].rows.size(); ++k) {
        const MagnetExpect& e = sc.segments[i].rows[k].expect;
        const std::string where = "segments[" + std::to_string(i) + "].rows[" + std::to_string(k) + "].expect";
        for (const auto& [key, ref] : {std::pair<const char*, std::string>{"speed_vs", e.speed_vs}, {"attraction_vs", e.attraction_vs}})
          if (!ref.empty() && !sc.findRow(ref))
            throw MagnetScenarioError(origin + ": " + where + "." + key + ": no row named '" + ref + "'");
      }
    return sc;
  } catch (const ConfigError& e) {
    throw MagnetScenarioError(e.what());
  }
}

MagnetScenario loadMagnetScenario(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw MagnetScenarioError(path + ": cannot read the scenario file");
  std::stringstream text;
  text << in.rdbuf();
  return parseMagnetScenario(text.str(), path);
}

}  // namespace rotamag::bench
