#include "rotamag/planner/magnet_planner_config.h"

#include <yaml-cpp/yaml.h>

#include "rotamag/config/device_file.h"
#include "rotamag/config/environment_file.h"
#include "rotamag/config/yaml_reader.h"
#include "rotamag/device/device_types.h"

namespace rotamag {

std::string plannerRig(const std::string& path) {
  const YAML::Node root = loadYamlFile(path);
  const YamlReader r(path);
  if (!root.IsMap()) return "coils";  // loadPlannerConfig reports the shape
  const std::string rig = r.string(root, "", "rig", "coils");
  if (rig != "coils" && rig != "magnet") r.fail(root["rig"], "rig", "must be 'coils' or 'magnet'");
  return rig;
}

MagnetPlannerConfig loadMagnetPlannerConfig(const std::string& path) {
  const YAML::Node root = loadYamlFile(path);
  const YamlReader r(path);
  if (!root.IsMap()) r.fail(root, "(top level)", "must be a map of keys");
  r.onlyKeys(root, "", {"rig", "rate_hz", "active_device", "plant", "device", "localization_timeout", "magnet",
                        "lateral_search"});
  if (r.string(root, "", "rig", "") != "magnet") r.fail(root, "rig", "must be 'magnet' in a magnet planner file");
  MagnetPlannerConfig c;
  c.rate_hz = r.positive(root, "", "rate_hz", c.rate_hz);
  c.localization_timeout = r.positive(root, "", "localization_timeout", c.localization_timeout);
  const std::string plant = resolveRelative(path, r.requiredNonEmptyString(root, "", "plant"));
  const std::string device_file = resolveRelative(path, r.requiredNonEmptyString(root, "", "device"));
  const PlantEnvironment env = loadPlantEnvironment(plant);
  const DeviceDescription desc = loadDeviceFile(device_file);
  c.device = std::shared_ptr<const device::DeviceModel>(device::makeDeviceModel(desc, env.environment));
  c.active_device = r.string(root, "", "active_device", desc.device_id);
  if (c.active_device != desc.device_id)
    r.fail(root["active_device"], "active_device",
           "'" + c.active_device + "' is not the device of " + device_file + " ('" + desc.device_id + "')");

  const YAML::Node m = root["magnet"];
  if (r.has(root, "magnet")) {
    r.onlyKeys(m, "magnet", {"moment", "box_min", "box_max", "cameras", "sightline_clearance", "sync_margin",
                             "state_timeout", "path_end_tolerance", "path_lookahead"});
    c.actuator_moment = r.positive(m, "magnet", "moment", c.actuator_moment);
    c.limits.box_min = r.vec3(m, "magnet", "box_min", c.limits.box_min);
    c.limits.box_max = r.vec3(m, "magnet", "box_max", c.limits.box_max);
    if (r.has(m, "cameras")) {
      const YAML::Node cams = m["cameras"];
      if (!cams.IsSequence()) r.fail(cams, "magnet.cameras", "must be a list of camera centres [x, y, z]");
      for (std::size_t i = 0; i < cams.size(); ++i)
        c.limits.cameras.push_back(r.vec3(cams[i], "magnet.cameras[" + std::to_string(i) + "]"));
    }
    c.limits.sightline_clearance = r.number(m, "magnet", "sightline_clearance", c.limits.sightline_clearance, 0.0);
    c.sync_margin = r.number(m, "magnet", "sync_margin", c.sync_margin, 1e-3, 1.0);
    c.magnet_state_timeout = r.positive(m, "magnet", "state_timeout", c.magnet_state_timeout);
    c.path_end_tolerance = r.positive(m, "magnet", "path_end_tolerance", c.path_end_tolerance);
    c.path_lookahead = r.positive(m, "magnet", "path_lookahead", c.path_lookahead);
    for (int i = 0; i < 3; ++i)
      if (!(c.limits.box_min[i] < c.limits.box_max[i])) r.fail(m["box_max"], "magnet.box_max", "must exceed box_min");
  }
  const YAML::Node ls = root["lateral_search"];
  if (r.has(root, "lateral_search")) {
    r.onlyKeys(ls, "lateral_search", {"initial_rate", "raise_rate", "backoff", "stepout_ratio", "window", "settle"});
    auto& s = c.lateral_search;
    s.initial_rate = r.positive(ls, "lateral_search", "initial_rate", s.initial_rate);
    s.raise_rate = r.positive(ls, "lateral_search", "raise_rate", s.raise_rate);
    s.backoff = r.number(ls, "lateral_search", "backoff", s.backoff, 0.05, 0.99);
    s.stepout_ratio = r.number(ls, "lateral_search", "stepout_ratio", s.stepout_ratio, 0.05, 0.95);
    s.window = r.positive(ls, "lateral_search", "window", s.window);
    s.settle = r.positive(ls, "lateral_search", "settle", s.settle);
  }
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(path + ": " + e.what());
  }
  return c;
}

}  // namespace rotamag
