#include "rotamag/config/device_calibration.h"

#include <algorithm>
#include <iterator>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "rotamag/config/coil_config.h"

namespace rotamag {
namespace {

double positive(const YAML::Node& n, const std::string& key, const std::string& where) {
  if (!n[key]) throw ConfigError(where + ": missing key '" + key + "'");
  double v = 0;
  try {
    v = n[key].as<double>();
  } catch (const YAML::Exception&) {
    throw ConfigError(where + ": key '" + key + "' is not a number");
  }
  if (!std::isfinite(v) || v <= 0) throw ConfigError(where + ": key '" + key + "' must be finite and > 0");
  return v;
}

}  // namespace

void DeviceCalibration::validate(const std::string& where) const {
  auto bad = [&](const std::string& what) { throw ConfigError(where + ": " + what); };
  if (device_id.empty()) bad("device_id is empty");
  if (!(mobility.d11 > 0) || !std::isfinite(mobility.d11)) bad("d11 must be finite and > 0");
  if (!(mobility.d22 > 0) || !std::isfinite(mobility.d22)) bad("d22 must be finite and > 0");
  if (!(mobility.e11 > 0) || !std::isfinite(mobility.e11)) bad("e11 must be finite and > 0 (right-handed helix)");
  if (!(weight >= 0) || !std::isfinite(weight)) bad("weight must be finite and >= 0");
  if (!gravity_direction.allFinite() || gravity_direction.norm() < 1e-9) bad("gravity_direction must be a non-zero vector");
  if (!(step_out_frequency > 0) || !std::isfinite(step_out_frequency)) bad("step_out_frequency must be finite and > 0");
  if (!(field_magnitude > 0) || !std::isfinite(field_magnitude)) bad("field_magnitude must be finite and > 0");
  if (!(max_axis_rate >= 0) || !std::isfinite(max_axis_rate)) bad("max_axis_rate must be finite and >= 0");
  const AxisResponse& r = axis_response;
  if (!(r.time_constant >= 0) || !std::isfinite(r.time_constant)) bad("axis_response.time_constant must be finite and >= 0");
  if (r.measured()) {
    if (!(r.omega > 0) || !std::isfinite(r.omega)) bad("axis_response.omega must be finite and > 0");
    if (!(r.step > 0) || !(r.step < kPi)) bad("axis_response.step must be in (0, pi) rad");
    if (!(r.steady_offset >= 0) || !(r.steady_offset <= kPi)) bad("axis_response.steady_offset must be in [0, pi] rad");
    if (!(r.hover_offset >= 0) || !(r.hover_offset <= kPi)) bad("axis_response.hover_offset must be in [0, pi] rad");
  }
}

namespace {

DeviceCalibration readCalibration(const YAML::Node& root, const std::string& path) {
  // Unknown keys are errors (a misspelt key must not silently fall back to a default): the keys
  // saveDeviceCalibration writes, and max_axis_rate.
  static const char* const kKeys[] = {"device_id",       "d11",     "d22",           "e11",
                                      "weight",          "gravity_direction",        "step_out_frequency",
                                      "field_magnitude", "max_axis_rate",            "source",
                                      "axis_response"};
  for (const auto& kv : root) {
    const std::string k = kv.first.as<std::string>();
    if (std::find(std::begin(kKeys), std::end(kKeys), k) == std::end(kKeys))
      throw ConfigError(path + ":" + std::to_string(kv.first.Mark().line + 1) + ": unknown key '" + k +
                        "' (allowed: device_id, d11, d22, e11, weight, gravity_direction, step_out_frequency, "
                        "field_magnitude, max_axis_rate, source, axis_response)");
  }
  DeviceCalibration c;
  if (!root["device_id"]) throw ConfigError(path + ": missing key 'device_id'");
  c.device_id = root["device_id"].as<std::string>();
  c.mobility.d11 = positive(root, "d11", path);
  c.mobility.d22 = positive(root, "d22", path);
  c.mobility.e11 = positive(root, "e11", path);
  if (!root["weight"]) throw ConfigError(path + ": missing key 'weight'");
  c.weight = root["weight"].as<double>();
  if (root["gravity_direction"]) {
    auto g = root["gravity_direction"];
    if (!g.IsSequence() || g.size() != 3) throw ConfigError(path + ": 'gravity_direction' must be [gx, gy, gz]");
    c.gravity_direction = Vec3(g[0].as<double>(), g[1].as<double>(), g[2].as<double>());
  }
  c.step_out_frequency = positive(root, "step_out_frequency", path);
  c.field_magnitude = positive(root, "field_magnitude", path);
  if (root["max_axis_rate"]) c.max_axis_rate = positive(root, "max_axis_rate", path);
  if (root["source"]) c.source = root["source"].as<std::string>();
  if (const YAML::Node r = root["axis_response"]) {
    if (!r.IsMap()) throw ConfigError(path + ": 'axis_response' must be a map");
    const std::string where = path + ": axis_response";
    for (const auto& kv : r) {
      const std::string k = kv.first.as<std::string>();
      if (k != "omega" && k != "step" && k != "time_constant" && k != "steady_offset" && k != "hover_offset")
        throw ConfigError(where + ": unknown key '" + k + "'");
    }
    c.axis_response.omega = positive(r, "omega", where);
    c.axis_response.step = positive(r, "step", where);
    c.axis_response.time_constant = positive(r, "time_constant", where);
    c.axis_response.steady_offset = r["steady_offset"] ? r["steady_offset"].as<double>() : 0.0;
    c.axis_response.hover_offset = r["hover_offset"] ? r["hover_offset"].as<double>() : 0.0;
  }
  c.validate(path);
  c.gravity_direction.normalize();
  return c;
}

}  // namespace

DeviceCalibration loadDeviceCalibration(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": cannot read calibration: " + e.what());
  }
  // A root that is not a map, or a value of the wrong shape (a list for device_id, a word for weight), made
  // yaml-cpp throw its own error past this reader (found by tests/fuzz calibration): file:line: what.
  if (!root.IsMap()) throw ConfigError(path + ": the calibration must be a mapping (device_id: ..., d11: ..., ...)");
  try {
    return readCalibration(root, path);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + (e.mark.is_null() ? "" : ":" + std::to_string(e.mark.line + 1)) + ": " + e.msg);
  }
}

void saveDeviceCalibration(const DeviceCalibration& c, const std::string& path, const std::string& comment) {
  c.validate(path);
  std::ostringstream os;
  os << std::setprecision(10);
  os << "# Device calibration for the field planner (seed ch.2 sec.4.3; d = A^-1, e11 = -b11/a11, eq 40-41).\n";
  if (!comment.empty()) {
    std::istringstream lines(comment);
    for (std::string line; std::getline(lines, line);) os << "# " << line << "\n";
  }
  os << "device_id: " << c.device_id << "\n";
  os << "d11: " << c.mobility.d11 << "        # m/(N s)\n";
  os << "d22: " << c.mobility.d22 << "        # m/(N s)\n";
  os << "e11: " << c.mobility.e11 << "        # m (propulsion per radian)\n";
  os << "weight: " << c.weight << "     # N, net of buoyancy\n";
  os << "gravity_direction: [" << c.gravity_direction.x() << ", " << c.gravity_direction.y() << ", "
     << c.gravity_direction.z() << "]\n";
  os << "step_out_frequency: " << c.step_out_frequency << "   # rad/s\n";
  os << "field_magnitude: " << c.field_magnitude << "     # T\n";
  if (c.max_axis_rate > 0) os << "max_axis_rate: " << c.max_axis_rate << "   # rad/s\n";
  if (c.axis_response.measured()) {
    const AxisResponse& r = c.axis_response;
    os << "axis_response:               # rotamag calibrate axis-response: x_h after a step of x~ at hover\n";
    os << "  omega: " << r.omega << "          # rad/s\n";
    os << "  step: " << r.step << "           # rad\n";
    os << "  time_constant: " << r.time_constant << "  # s, 63 % followed\n";
    os << "  steady_offset: " << r.steady_offset << "  # rad, left after the step\n";
    os << "  hover_offset: " << r.hover_offset << "   # rad, x_h from the vertical in hover\n";
  }
  os << "source: " << (c.source.empty() ? "unknown" : c.source) << "\n";
  std::ofstream f(path);
  if (!f) throw ConfigError(path + ": cannot write calibration file");
  f << os.str();
  if (!f) throw ConfigError(path + ": write failed");
}

}  // namespace rotamag
