#include "magnet_task_file.h"

#include <yaml-cpp/yaml.h>

#include "rotamag/config/yaml_reader.h"

namespace rotamag {

MagnetTaskSpec loadMagnetTask(const std::string& path) {
  const YAML::Node root = loadYamlFile(path);
  const YamlReader r(path);
  if (!root.IsMap()) r.fail(root, "(top level)", "must be a map of keys");
  r.onlyKeys(root, "", {"device_id", "placement", "field_axis", "direction", "path", "offset", "trajectory",
                        "actuator_axis", "distance", "spin_rate", "profile", "allow_step_out", "duration"});
  MagnetTaskSpec t;
  t.device_id = r.string(root, "", "device_id", "");
  const std::string placement = r.requiredNonEmptyString(root, "", "placement");
  if (placement == "relative")
    t.placement = 0;
  else if (placement == "trajectory")
    t.placement = 1;
  else if (placement == "fixed_axis")
    t.placement = 2;
  else
    r.fail(root["placement"], "placement", "must be relative, trajectory or fixed_axis");
  const std::string profile = r.string(root, "", "profile", "constant");
  if (profile == "constant")
    t.profile = 0;
  else if (profile == "lateral_law")
    t.profile = 1;
  else if (profile == "lateral_search")
    t.profile = 2;
  else
    r.fail(root["profile"], "profile", "must be constant, lateral_law or lateral_search");
  t.field_axis = r.vec3(root, "", "field_axis", t.field_axis);
  t.direction = r.vec3(root, "", "direction", t.direction);
  t.offset = r.vec3(root, "", "offset", t.offset);
  t.actuator_axis = r.vec3(root, "", "actuator_axis", t.actuator_axis);
  if (r.has(root, "path")) {
    const YAML::Node p = root["path"];
    if (!p.IsSequence()) r.fail(p, "path", "must be a list of points [x, y, z]");
    for (std::size_t i = 0; i < p.size(); ++i) t.path.push_back(r.vec3(p[i], "path[" + std::to_string(i) + "]"));
  }
  if (r.has(root, "trajectory")) {
    const YAML::Node tr = root["trajectory"];
    if (!tr.IsSequence()) r.fail(tr, "trajectory", "must be a list of {position, speed}");
    for (std::size_t i = 0; i < tr.size(); ++i) {
      const std::string ctx = "trajectory[" + std::to_string(i) + "]";
      r.onlyKeys(tr[i], ctx, {"position", "speed"});
      const auto p = r.requiredNumbers(tr[i], ctx, "position", 3);
      const double speed = i == 0 ? r.number(tr[i], ctx, "speed", 0.0, 0.0) : r.requiredPositive(tr[i], ctx, "speed");
      t.trajectory.emplace_back(Vec3(p[0], p[1], p[2]), speed);
    }
  }
  t.distance = r.number(root, "", "distance", 0.0, 0.0);
  t.spin_rate = r.requiredPositive(root, "", "spin_rate");
  t.allow_step_out = r.boolean(root, "", "allow_step_out", false);
  t.duration = r.number(root, "", "duration", 0.0, 0.0);
  return t;
}

}  // namespace rotamag
