// deploy/config/coils.yaml -> CoilConfig (seed ch.2 sec.4.1, Table 1), validated on load.
// Every error names the file, the line, the key path and the reason, and is thrown as ConfigError.
#include "rotamag/config/coil_config.h"
#include "rotamag/config/yaml_reader.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <initializer_list>
#include <sstream>
#include <string>
#include <utility>

namespace rotamag {
namespace {

using Reader = YamlReader;

HelmholtzPair readPair(const Reader& r, const YAML::Node& n, int index) {
  const std::string ctx = "pairs[" + std::to_string(index) + "]";
  r.onlyKeys(n, ctx, {"name", "axis", "center", "radius", "separation", "turns_per_coil", "resistance", "inductance"});
  HelmholtzPair p;
  p.name = r.requiredNonEmptyString(n, ctx, "name");
  const Vec3 axis = r.vec3(r.require(n, ctx, "axis"), ctx + ".axis");
  const double scale = axis.cwiseAbs().maxCoeff();
  if (scale == 0.0) r.fail(n["axis"], ctx + ".axis", "must be non-zero (it is normalised to a unit vector)");
  p.axis = (axis / scale).normalized();
  p.center = r.vec3(n, ctx, "center", p.center);
  p.radius = r.requiredPositive(n, ctx, "radius");
  p.separation = r.requiredPositive(n, ctx, "separation");
  p.turns_per_coil = r.requiredPositive(n, ctx, "turns_per_coil");
  p.resistance = r.requiredPositive(n, ctx, "resistance");
  p.inductance = r.requiredPositive(n, ctx, "inductance");
  return p;
}

AmplifierLimits readAmplifier(const Reader& r, const YAML::Node& n, const std::string& ctx) {
  r.onlyKeys(n, ctx, {"continuous_current", "peak_current", "supply_voltage", "voltage_headroom"});
  AmplifierLimits a;
  a.continuous_current = r.requiredPositive(n, ctx, "continuous_current");
  a.peak_current = r.requiredPositive(n, ctx, "peak_current");
  a.supply_voltage = r.requiredPositive(n, ctx, "supply_voltage");
  const YAML::Node h = r.require(n, ctx, "voltage_headroom");
  a.voltage_headroom = r.number(h, ctx + ".voltage_headroom");
  if (a.voltage_headroom < 0.0) r.fail(h, ctx + ".voltage_headroom", "must be >= 0");
  if (a.peak_current < a.continuous_current)
    r.fail(n["peak_current"], ctx + ".peak_current", "must be >= continuous_current");
  if (a.voltage_headroom >= a.supply_voltage)
    r.fail(h, ctx + ".voltage_headroom", "must be < supply_voltage (no usable output voltage left)");
  return a;
}

}  // namespace

std::array<ChannelLimits, 3> CoilConfig::channelLimits() const {
  std::array<ChannelLimits, 3> out;
  for (int c = 0; c < 3; ++c) {
    out[c].max_current = amplifiers[c].continuous_current;
    out[c].max_voltage = amplifiers[c].supply_voltage - amplifiers[c].voltage_headroom;
    out[c].resistance = system.pair(c).resistance;
    out[c].inductance = system.pair(c).inductance;
  }
  return out;
}

CoilConfig defaultCoilConfig() {
  CoilConfig cfg;
  cfg.system = CoilSystem::seedTable1();
  cfg.field_per_amp = cfg.system.fieldPerAmpMatrix(Vec3::Zero());
  cfg.calibration_from_model = true;
  cfg.amplifiers = {AmplifierLimits{}, AmplifierLimits{}, AmplifierLimits{}};
  return cfg;
}

CoilConfig loadCoilConfig(const std::string& path) {
  const Reader r(path);
  const YAML::Node root = loadYamlFile(path);
  if (!root.IsMap()) r.fail(root, "(top level)", "must be a map with keys pairs, calibration, amplifiers");
  // pairs: exactly three, in channel order x, y, z.
  const YAML::Node pairs = r.require(root, "", "pairs");
  r.onlyKeys(root, "", {"pairs", "calibration", "amplifiers"});
  if (!pairs.IsSequence() || pairs.size() != 3)
    r.fail(pairs, "pairs", "must be a list of exactly 3 Helmholtz pairs (channels x, y, z), got " +
                               std::to_string(pairs.IsSequence() ? pairs.size() : 0));
  std::array<HelmholtzPair, 3> hp;
  for (int c = 0; c < 3; ++c) hp[c] = readPair(r, pairs[c], c);

  CoilConfig cfg;
  try {
    cfg.system = CoilSystem(hp);
  } catch (const std::invalid_argument& e) {
    r.fail(pairs, "pairs", e.what());
  }

  // amplifiers: one map for all channels, or a list of three.
  const YAML::Node amps = r.require(root, "", "amplifiers");
  if (amps.IsMap()) {
    const AmplifierLimits a = readAmplifier(r, amps, "amplifiers");
    cfg.amplifiers = {a, a, a};
  } else if (amps.IsSequence() && amps.size() == 3) {
    for (int c = 0; c < 3; ++c) cfg.amplifiers[c] = readAmplifier(r, amps[c], "amplifiers[" + std::to_string(c) + "]");
  } else {
    r.fail(amps, "amplifiers", "must be one map (all channels) or a list of exactly 3 maps");
  }

  // calibration: field per ampere at the centre, rows = field x, y, z, columns = channel.
  const YAML::Node cal = root["calibration"];
  std::string cal_key = "pairs";  // where a singular model calibration comes from
  if (!cal.IsDefined() || cal.IsNull()) {
    cfg.field_per_amp = cfg.system.fieldPerAmpMatrix(Vec3::Zero());
    cfg.calibration_from_model = true;
  } else {
    r.onlyKeys(cal, "calibration", {"source", "matrix"});
    const YAML::Node src = r.require(cal, "calibration", "source");
    const std::string s = src.IsScalar() ? src.Scalar() : "";
    if (s == "model") {
      if (cal["matrix"].IsDefined()) r.fail(cal["matrix"], "calibration.matrix", "given but calibration.source is 'model'");
      cfg.field_per_amp = cfg.system.fieldPerAmpMatrix(Vec3::Zero());
      cfg.calibration_from_model = true;
    } else if (s == "measured") {
      const YAML::Node m = r.require(cal, "calibration", "matrix");
      if (!m.IsSequence() || m.size() != 3) r.fail(m, "calibration.matrix", "must be 3 rows of 3 numbers [T/A]");
      for (int row = 0; row < 3; ++row) {
        const std::string key = "calibration.matrix[" + std::to_string(row) + "]";
        cfg.field_per_amp.row(row) = r.vec3(m[row], key).transpose();
      }
      cfg.calibration_from_model = false;
      cal_key = "calibration.matrix";
    } else {
      r.fail(src, "calibration.source", "must be 'model' or 'measured' (got '" + s + "')");
    }
  }

  // The allocator checks the calibration for singularity and the derived limits for sanity.
  try {
    const FieldAllocator check(cfg.field_per_amp, cfg.channelLimits());
    (void)check;
  } catch (const std::invalid_argument& e) {
    r.fail(cal_key == "pairs" ? pairs : cal["matrix"], cal_key, e.what());
  }
  return cfg;
}

std::string configPath(const std::string& relative) {
  if (!relative.empty() && relative.front() == '/') return relative;
  const char* env = std::getenv("ROTAMAG_CONFIG_DIR");
  const std::string dir = (env && *env) ? std::string(env) : std::string(ROTAMAG_SOURCE_DIR) + "/deploy/config";
  if (relative.empty()) return dir;
  return dir.back() == '/' ? dir + relative : dir + "/" + relative;
}

}  // namespace rotamag
