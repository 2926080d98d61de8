#include "teleop_config.h"

#include <cmath>
#include <stdexcept>

#include <linux/input-event-codes.h>
#include <yaml-cpp/yaml.h>

#include "rotamag/config/coil_config.h"
#include "rotamag/config/yaml_reader.h"
#include "teleop_events.h"

namespace rotamag::teleop {

void validate(const TeleopConfig& c) {
  if (c.device_id.empty()) throw std::invalid_argument("teleop: device must not be empty");
  if (!(std::isfinite(c.rate_hz) && c.rate_hz > 0)) throw std::invalid_argument("teleop: rate_hz must be > 0");
  if (!(std::isfinite(c.command_timeout) && c.command_timeout >= 2 / c.rate_hz))
    throw std::invalid_argument("teleop: command_timeout must be >= 2 / rate_hz (" + std::to_string(2 / c.rate_hz) +
                                " s): the lease must outlast the gap between two commands");
  if (!(std::isfinite(c.input_timeout) && c.input_timeout >= 0))
    throw std::invalid_argument("teleop: input_timeout must be >= 0 s (0 = never)");
  if (!(c.dead_zone >= 0 && c.dead_zone < 1)) throw std::invalid_argument("teleop: dead_zone must be in [0, 1)");
  if (!(std::isfinite(c.speed_scale) && c.speed_scale > 0))
    throw std::invalid_argument("teleop: speed_scale must be > 0 m/s");
  bool any = false;
  for (const AxisMapping& a : c.axes) any = any || a.mapped;
  if (!any) throw std::invalid_argument("teleop: axes must map at least one of x, y, z");
}

TeleopConfig loadTeleopConfig(const std::string& path) {
  const YAML::Node root = loadYamlFile(path);
  const YamlReader r(path);
  TeleopConfig c;
  if (root.IsNull()) throw ConfigError(path + ": empty file (needs at least 'axes')");
  r.requireMap(root, "");
  r.onlyKeys(root, "", {"device", "input", "rate_hz", "command_timeout", "input_timeout", "deadman", "dead_zone",
                        "speed_scale", "axes"});
  c.device_id = r.string(root, "", "device", c.device_id);
  if (c.device_id.empty()) r.fail(root["device"], "device", "must not be empty");
  c.input = r.string(root, "", "input", c.input);
  c.rate_hz = r.positive(root, "", "rate_hz", c.rate_hz);
  c.command_timeout = r.positive(root, "", "command_timeout", c.command_timeout);
  if (c.command_timeout < 2 / c.rate_hz)
    r.fail(root["command_timeout"], "command_timeout",
           "must be >= 2 / rate_hz = " + std::to_string(2 / c.rate_hz) + " s (the lease must outlast two commands)");
  c.input_timeout = r.number(root, "", "input_timeout", c.input_timeout, 0.0);
  c.dead_zone = r.number(root, "", "dead_zone", c.dead_zone, 0.0);
  if (c.dead_zone >= 1) r.fail(root["dead_zone"], "dead_zone", "must be < 1 (a fraction of full deflection)");
  c.speed_scale = r.positive(root, "", "speed_scale", c.speed_scale);
  c.deadman_name = r.string(root, "", "deadman", c.deadman_name);
  try {
    c.deadman_code = eventCodeFromName(EV_KEY, c.deadman_name);
  } catch (const std::invalid_argument& e) {
    r.fail(root["deadman"], "deadman", e.what());
  }
  const YAML::Node axes = r.require(root, "", "axes");
  r.requireMap(axes, "axes");
  r.onlyKeys(axes, "axes", {"x", "y", "z"});
  const char* names[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    if (!r.has(axes, names[i])) continue;
    const std::string ctx = std::string("axes.") + names[i];
    const YAML::Node a = axes[names[i]];
    r.requireMap(a, ctx);
    r.onlyKeys(a, ctx, {"axis", "invert"});
    AxisMapping& m = c.axes[i];
    m.mapped = true;
    m.name = r.requiredNonEmptyString(a, ctx, "axis");
    try {
      m.code = eventCodeFromName(EV_ABS, m.name);
    } catch (const std::invalid_argument& e) {
      r.fail(a["axis"], ctx + ".axis", e.what());
    }
    m.invert = r.boolean(a, ctx, "invert", false);
  }
  try {
    validate(c);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(path + ": " + e.what());
  }
  return c;
}

}  // namespace rotamag::teleop
