#include "rotamag/planner/planner_config.h"

#include <cmath>

#include <yaml-cpp/yaml.h>

#include "rotamag/config/coil_config.h"
#include "rotamag/config/yaml_reader.h"

namespace rotamag {

PlannerConfig loadPlannerConfig(const std::string& path) {
  const YAML::Node root = loadYamlFile(path);
  PlannerConfig c;
  const YamlReader r(path);
  if (root.IsNull()) throw ConfigError(path + ": empty file (needs at least 'devices')");
  if (!root.IsMap()) r.fail(root, "(top level)", "must be a map of keys");
  r.onlyKeys(root, "", {"rig", "rate_hz", "active_device", "devices", "limits", "closed_loop"});
  if (r.string(root, "", "rig", "coils") != "coils")
    r.fail(root["rig"], "rig", "must be 'coils' here (a magnet rig's planner file is read by loadMagnetPlannerConfig)");
  // Every number here is a rate, a limit or a gain: finite and > 0 (r.positive). An absent section keeps all its
  // defaults.
  c.rate_hz = r.positive(root, "", "rate_hz", c.rate_hz);
  const YAML::Node lim = root["limits"];
  if (lim.IsDefined() && !lim.IsNull()) {
    r.onlyKeys(lim, "limits",
               {"max_speed", "max_acceleration", "step_out_margin", "max_axis_rate", "workspace_min", "workspace_max"});
    const bool has_min = lim["workspace_min"].IsDefined(), has_max = lim["workspace_max"].IsDefined();
    if (has_min != has_max)
      r.fail(has_min ? lim["workspace_min"] : lim["workspace_max"], "limits", "workspace_min and workspace_max go together");
    c.workspace_min = r.vec3(lim, "limits", "workspace_min", c.workspace_min);
    c.workspace_max = r.vec3(lim, "limits", "workspace_max", c.workspace_max);
    if (has_min && !(c.workspace_min.array() < c.workspace_max.array()).all())
      r.fail(lim["workspace_max"], "limits.workspace_max", "must exceed workspace_min in x, y and z");
  }
  c.limits.max_speed = r.positive(lim, "limits", "max_speed", c.limits.max_speed);
  c.limits.max_acceleration = r.positive(lim, "limits", "max_acceleration", c.limits.max_acceleration);
  c.limits.step_out_margin = r.positive(lim, "limits", "step_out_margin", c.limits.step_out_margin);
  c.limits.max_axis_rate = r.positive(lim, "limits", "max_axis_rate", c.limits.max_axis_rate);
  if (c.limits.step_out_margin > 1) r.fail(lim["step_out_margin"], "limits.step_out_margin", "must be <= 1");

  const YAML::Node cl = root["closed_loop"];
  if (cl.IsDefined() && !cl.IsNull()) {
    r.onlyKeys(cl, "closed_loop",
               {"kp", "ki", "max_integral_velocity", "default_speed", "tolerance", "lateral_gain",
                "correction_time_constant", "localization_timeout", "step_on_pose", "omega_about_localized_axis", "gains", "damping"});
    c.step_on_pose = r.boolean(cl, "closed_loop", "step_on_pose", c.step_on_pose);
    c.omega_about_localized_axis =
        r.boolean(cl, "closed_loop", "omega_about_localized_axis", c.omega_about_localized_axis);
    if (const YAML::Node g = cl["gains"]) {
      const std::string v = g.IsScalar() ? g.as<std::string>() : "";
      if (v != "device" && v != "fixed") r.fail(g, "closed_loop.gains", "must be 'device' or 'fixed'");
      c.gains.from_device = v == "device";
    }
  }
  c.gains.damping = r.positive(cl, "closed_loop", "damping", c.gains.damping);
  c.closed_loop.kp = r.positive(cl, "closed_loop", "kp", c.closed_loop.kp);
  c.closed_loop.ki = r.positive(cl, "closed_loop", "ki", c.closed_loop.ki);
  c.closed_loop.max_integral_velocity =
      r.positive(cl, "closed_loop", "max_integral_velocity", c.closed_loop.max_integral_velocity);
  c.closed_loop.default_speed = r.positive(cl, "closed_loop", "default_speed", c.closed_loop.default_speed);
  c.closed_loop.tolerance = r.positive(cl, "closed_loop", "tolerance", c.closed_loop.tolerance);
  c.closed_loop.lateral_gain = r.positive(cl, "closed_loop", "lateral_gain", c.closed_loop.lateral_gain);
  c.closed_loop.correction_time_constant =
      r.positive(cl, "closed_loop", "correction_time_constant", c.closed_loop.correction_time_constant);
  c.closed_loop.max_speed = 0.98 * c.limits.max_speed;  // stays strictly inside the planner's own check
  c.closed_loop.max_acceleration = c.limits.max_acceleration;
  c.localization_timeout = r.positive(cl, "closed_loop", "localization_timeout", c.localization_timeout);
  try {
    c.closed_loop.validate();
  } catch (const std::exception& e) {
    throw ConfigError(path + ": closed_loop: " + e.what());
  }

  const YAML::Node devs = root["devices"];
  if (!devs || !devs.IsSequence() || devs.size() == 0)
    throw ConfigError(path + ": 'devices' must list at least one {calibration: FILE}");
  // Through the reader's accessors: a raw as<std::string>() on a list let yaml-cpp's own error out (found by
  // tests/fuzz planner).
  for (std::size_t i = 0; i < devs.size(); ++i) {
    const YAML::Node d = devs[i];
    const std::string key = "devices[" + std::to_string(i) + "]";
    r.requireMap(d, key);
    if (!d["calibration"]) throw ConfigError(path + ": each device needs a 'calibration' file");
    c.devices.push_back(loadDeviceCalibration(resolveRelative(path, r.requiredNonEmptyString(d, key, "calibration"))));
  }
  c.active_device = r.string(root, "", "active_device", c.devices.front().device_id);
  bool found = false;
  for (const auto& d : c.devices) found = found || d.device_id == c.active_device;
  if (!found) throw ConfigError(path + ": active_device '" + c.active_device + "' has no calibration");
  return c;
}

}  // namespace rotamag
