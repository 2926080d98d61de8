// deploy/config/drive.yaml -> DriveConfig. Every key is optional (defaults in drive_config.h); unknown keys,
// wrong types and out-of-range values are errors naming the file, line and key.
#include "rotamag/drive/drive_config.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <initializer_list>
#include <sstream>

#include "rotamag/config/coil_config.h"
#include "rotamag/config/yaml_reader.h"

namespace rotamag::drive {
namespace {

using Reader = YamlReader;

void check(bool ok, const std::string& source, const std::string& key, const std::string& why) {
  if (!ok) throw ConfigError(source + ": " + key + ": " + why);
}

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace

RotatingFieldLimits DriveConfig::synthesisLimits() const {
  RotatingFieldLimits l;
  l.max_axis_rate = max_axis_rate;
  l.max_omega_accel = max_omega_accel;
  l.max_magnitude_rate = max_magnitude_rate;
  l.ramp_down_rate = ramp_down_rate;
  l.max_phase_rate = max_phase_rate;
  l.hold_below_omega = hold_below_omega;
  l.hold_swing_amplitude = hold_swing_amplitude;
  l.hold_swing_frequency = hold_swing_frequency;
  return l;
}

DriveCoreConfig DriveConfig::coreConfig() const {
  DriveCoreConfig c;
  c.watchdog_timeout = watchdog_timeout;
  c.shutdown_ramp_time = shutdown_ramp_time;
  c.start_enabled = start_enabled;
  c.stream_horizon = stream_horizon;
  c.stream_period = 1.0 / rate_hz;
  for (auto& m : c.safe_outputs.motion) {
    m.kind = SafeMotion::Kind::kRampToZero;  // every channel ramps to 0 A (the coils' safe output)
    m.time = safe_ramp_time;
  }
  return c;
}

SetpointLimits DriveConfig::setpointLimits() const { return {max_omega, max_field}; }

void validate(const DriveConfig& c, const std::string& src) {
  check(c.port == "sim" || c.port == "comedi", src, "port", "must be sim or comedi (got '" + c.port + "')");
  check(std::isfinite(c.rate_hz) && c.rate_hz >= 10 && c.rate_hz <= 20000, src, "rate_hz",
        "must be in [10, 20000] Hz (got " + num(c.rate_hz) + ")");
  check(std::isfinite(c.status_rate_hz) && c.status_rate_hz > 0 && c.status_rate_hz <= c.rate_hz, src,
        "status_rate_hz", "must be in (0, rate_hz] (got " + num(c.status_rate_hz) + ")");
  check(std::isfinite(c.state_rate_hz) && c.state_rate_hz > 0 && c.state_rate_hz <= c.rate_hz, src,
        "state_rate_hz", "must be in (0, rate_hz] (got " + num(c.state_rate_hz) + ")");
  check(std::isfinite(c.watchdog_timeout) && c.watchdog_timeout > 2.0 / c.rate_hz && c.watchdog_timeout <= 60, src,
        "watchdog_timeout", "must be in (2 loop periods, 60] s (got " + num(c.watchdog_timeout) + ")");
  auto positive = [&](double v, const char* key) {
    check(std::isfinite(v) && v > 0, src, key, "must be finite and > 0 (got " + num(v) + ")");
  };
  positive(c.ramp_down_rate, "ramp_down_rate");
  check(std::isfinite(c.stream_horizon) && c.stream_horizon >= 0 && c.stream_horizon * c.rate_hz <= 255.0 &&
            (c.stream_horizon == 0 || c.stream_horizon * c.rate_hz >= 2.0),
        src, "stream.horizon",
        "must be 0 (off) or 2..255 loop periods (got " + num(c.stream_horizon) + " s at " + num(c.rate_hz) + " Hz)");
  positive(c.safe_ramp_time, "stream.safe_ramp_time");
  positive(c.shutdown_ramp_time, "shutdown_ramp_time");
  positive(c.max_axis_rate, "max_axis_rate");
  positive(c.max_omega_accel, "max_omega_accel");
  positive(c.max_magnitude_rate, "max_magnitude_rate");
  positive(c.max_phase_rate, "max_phase_rate");
  check(std::isfinite(c.hold_below_omega) && c.hold_below_omega >= 0, src, "axis_hold.below_omega",
        "must be finite and >= 0 (0 = off; got " + num(c.hold_below_omega) + ")");
  check(std::isfinite(c.hold_swing_amplitude) && c.hold_swing_amplitude > 0 && c.hold_swing_amplitude <= kPi / 2, src,
        "axis_hold.swing_amplitude", "must be in (0, pi/2] rad (got " + num(c.hold_swing_amplitude) + ")");
  check(std::isfinite(c.hold_swing_frequency) && c.hold_swing_frequency > 0 && c.hold_swing_frequency <= c.rate_hz / 20,
        src, "axis_hold.swing_frequency",
        "must be in (0, rate_hz / 20] Hz (got " + num(c.hold_swing_frequency) + ")");
  check(std::isfinite(c.max_omega) && c.max_omega >= 0, src, "max_omega", "must be finite and >= 0 (got " + num(c.max_omega) + ")");
  positive(c.max_field, "max_field");
  check(c.max_field <= 1.0, src, "max_field", "must be <= 1 T (got " + num(c.max_field) + "; units are tesla)");
  check(std::isfinite(c.allocation_margin) && c.allocation_margin > 0 && c.allocation_margin <= 1, src,
        "allocation_margin", "must be in (0, 1] (got " + num(c.allocation_margin) + ")");
  const ComediPortConfig& m = c.comedi;
  check(!m.device.empty(), src, "comedi.device", "must not be empty");
  check(m.subdevice >= -1, src, "comedi.subdevice", "must be -1 (auto) or >= 0");
  check(m.range >= -1, src, "comedi.range", "must be -1 (find by voltage_range) or a range index >= 0");
  check(m.voltage_range[0] < m.voltage_range[1], src, "comedi.voltage_range", "must be [min, max] with min < max");
  for (int i = 0; i < 3; ++i) {
    const std::string idx = "[" + std::to_string(i) + "]";
    check(m.channels[i] >= 0, src, "comedi.channels" + idx, "must be >= 0");
    for (int j = 0; j < i; ++j)
      check(m.channels[i] != m.channels[j], src, "comedi.channels", "must be three different channels");
    check(m.volts_per_amp[i] != 0 && std::isfinite(m.volts_per_amp[i]), src, "comedi.volts_per_amp" + idx,
          "must be finite and non-zero");
    check(std::isfinite(m.offset_volts[i]) && std::abs(m.offset_volts[i]) <= 1.0, src, "comedi.offset_volts" + idx,
          "must be within +-1 V (an offset trim, got " + num(m.offset_volts[i]) + ")");
  }
  const ComediMeasureConfig& a = m.measure;
  check(a.subdevice >= -1, src, "comedi.measure.subdevice", "must be -1 (auto) or >= 0");
  check(a.range >= -1, src, "comedi.measure.range", "must be -1 (find by voltage_range) or a range index >= 0");
  check(a.voltage_range[0] < a.voltage_range[1], src, "comedi.measure.voltage_range",
        "must be [min, max] with min < max");
  check(a.aref == "ground" || a.aref == "common" || a.aref == "diff", src, "comedi.measure.aref",
        "must be ground, common or diff (got '" + a.aref + "')");
  check(a.settle_ns >= 0 && a.settle_ns <= 100000, src, "comedi.measure.settle_ns", "must be in [0, 100000] ns");
  for (int i = 0; i < 3; ++i) {
    const std::string idx = "[" + std::to_string(i) + "]";
    check(a.channels[i] >= 0, src, "comedi.measure.channels" + idx, "must be >= 0");
    for (int j = 0; j < i; ++j)
      check(a.channels[i] != a.channels[j], src, "comedi.measure.channels", "must be three different channels");
    check(a.amps_per_volt[i] != 0 && std::isfinite(a.amps_per_volt[i]), src, "comedi.measure.amps_per_volt" + idx,
          "must be finite and non-zero");
    check(std::isfinite(a.offset_volts[i]) && std::abs(a.offset_volts[i]) <= 1.0, src,
          "comedi.measure.offset_volts" + idx, "must be within +-1 V (got " + num(a.offset_volts[i]) + ")");
  }
}

DriveConfig loadDriveConfig(const std::string& path) {
  const YAML::Node root = loadYamlFile(path);
  DriveConfig c;
  if (root.IsNull()) {
    validate(c, path);
    return c;
  }
  const Reader r(path);
  if (!root.IsMap()) r.fail(root, "(top level)", "must be a map of keys");
  r.onlyKeys(root, "",
             {"port", "rate_hz", "status_rate_hz", "state_rate_hz", "watchdog_timeout", "ramp_down_rate", "shutdown_ramp_time",
              "max_axis_rate", "max_omega_accel", "max_magnitude_rate", "max_phase_rate", "max_omega", "max_field",
              "allocation_margin", "start_enabled", "axis_hold", "stream", "comedi"});
  c.port = r.string(root, "", "port", c.port);
  c.rate_hz = r.number(root, "", "rate_hz", c.rate_hz);
  c.status_rate_hz = r.number(root, "", "status_rate_hz", c.status_rate_hz);
  c.state_rate_hz = r.number(root, "", "state_rate_hz", c.state_rate_hz);
  c.watchdog_timeout = r.number(root, "", "watchdog_timeout", c.watchdog_timeout);
  c.ramp_down_rate = r.number(root, "", "ramp_down_rate", c.ramp_down_rate);
  c.shutdown_ramp_time = r.number(root, "", "shutdown_ramp_time", c.shutdown_ramp_time);
  c.max_axis_rate = r.number(root, "", "max_axis_rate", c.max_axis_rate);
  c.max_omega_accel = r.number(root, "", "max_omega_accel", c.max_omega_accel);
  c.max_magnitude_rate = r.number(root, "", "max_magnitude_rate", c.max_magnitude_rate);
  c.max_phase_rate = r.number(root, "", "max_phase_rate", c.max_phase_rate);
  c.max_omega = r.number(root, "", "max_omega", c.max_omega);
  c.max_field = r.number(root, "", "max_field", c.max_field);
  const YAML::Node st = root["stream"];
  if (st.IsDefined() && !st.IsNull()) {
    r.onlyKeys(st, "stream", {"horizon", "safe_ramp_time"});
    c.stream_horizon = r.number(st, "stream", "horizon", c.stream_horizon);
    c.safe_ramp_time = r.number(st, "stream", "safe_ramp_time", c.safe_ramp_time);
  }
  c.allocation_margin = r.number(root, "", "allocation_margin", c.allocation_margin);
  c.start_enabled = r.boolean(root, "", "start_enabled", c.start_enabled);
  const YAML::Node ah = root["axis_hold"];
  if (ah.IsDefined() && !ah.IsNull()) {
    r.onlyKeys(ah, "axis_hold", {"below_omega", "swing_amplitude", "swing_frequency"});
    c.hold_below_omega = r.number(ah, "axis_hold", "below_omega", c.hold_below_omega);
    c.hold_swing_amplitude = r.number(ah, "axis_hold", "swing_amplitude", c.hold_swing_amplitude);
    c.hold_swing_frequency = r.number(ah, "axis_hold", "swing_frequency", c.hold_swing_frequency);
  }
  const YAML::Node cm = root["comedi"];
  if (cm.IsDefined() && !cm.IsNull()) {
    r.onlyKeys(cm, "comedi",
               {"device", "subdevice", "channels", "range", "voltage_range", "volts_per_amp", "offset_volts", "measure"});
    c.comedi.device = r.string(cm, "comedi", "device", c.comedi.device);
    c.comedi.subdevice = r.integer(cm, "comedi", "subdevice", c.comedi.subdevice);
    c.comedi.channels = r.list(cm, "comedi", "channels", c.comedi.channels);
    c.comedi.range = r.integer(cm, "comedi", "range", c.comedi.range);
    c.comedi.voltage_range = r.list(cm, "comedi", "voltage_range", c.comedi.voltage_range);
    c.comedi.volts_per_amp = r.list(cm, "comedi", "volts_per_amp", c.comedi.volts_per_amp);
    c.comedi.offset_volts = r.list(cm, "comedi", "offset_volts", c.comedi.offset_volts);
    const YAML::Node me = cm["measure"];
    if (me.IsDefined() && !me.IsNull()) {
      const char* k = "comedi.measure";
      r.onlyKeys(me, k, {"enabled", "subdevice", "channels", "range", "voltage_range", "aref", "amps_per_volt",
                         "offset_volts", "settle_ns"});
      ComediMeasureConfig& a = c.comedi.measure;
      a.enabled = r.boolean(me, k, "enabled", a.enabled);
      a.subdevice = r.integer(me, k, "subdevice", a.subdevice);
      a.channels = r.list(me, k, "channels", a.channels);
      a.range = r.integer(me, k, "range", a.range);
      a.voltage_range = r.list(me, k, "voltage_range", a.voltage_range);
      a.aref = r.string(me, k, "aref", a.aref);
      a.amps_per_volt = r.list(me, k, "amps_per_volt", a.amps_per_volt);
      a.offset_volts = r.list(me, k, "offset_volts", a.offset_volts);
      a.settle_ns = r.integer(me, k, "settle_ns", a.settle_ns);
    }
  }
  validate(c, path);
  return c;
}

}  // namespace rotamag::drive
