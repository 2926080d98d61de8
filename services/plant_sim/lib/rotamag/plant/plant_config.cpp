// plant.yaml -> PlantConfig, validated on load; the device files it lists go through rotamag::loadDeviceFile.
#include "rotamag/plant/plant_config.h"

#include <cmath>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <set>
#include <sstream>

#include "rotamag/config/environment_file.h"
#include "rotamag/config/yaml_reader.h"

namespace rotamag::plant {
namespace {

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// field_sources: [{type: coils} | {type: rotating_dipole, moment, moment_direction, spin_axis, position,
//                 orientation (w, x, y, z), spin_angle, commanded}]
std::vector<FieldSourceConfig> readFieldSources(const YamlReader& y, const YAML::Node& list) {
  if (!list.IsSequence() || list.size() == 0)
    y.fail(list, "field_sources", "must be a non-empty list of {type: coils} or {type: rotating_dipole, ...}");
  std::vector<FieldSourceConfig> out;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const std::string ctx = "field_sources[" + std::to_string(k) + "]";
    const YAML::Node n = list[k];
    y.requireMap(n, ctx);
    const std::string type = y.requiredNonEmptyString(n, ctx, "type");
    FieldSourceConfig f;
    if (type == "coils") {
      y.onlyKeys(n, ctx, {"type"});
      f.kind = FieldSourceConfig::Kind::kCoils;
    } else if (type == "rotating_dipole") {
      y.onlyKeys(n, ctx, {"type", "moment", "moment_direction", "spin_axis", "position", "orientation", "spin_angle",
                        "commanded"});
      f.kind = FieldSourceConfig::Kind::kRotatingDipole;
      f.magnet.moment = y.requiredPositive(n, ctx, "moment");
      f.magnet.moment_direction = y.vec3(n, ctx, "moment_direction", f.magnet.moment_direction);
      if (f.magnet.moment_direction.norm() < 1e-12) y.fail(n["moment_direction"], ctx + ".moment_direction", "must not be zero");
      f.magnet.spin_axis = y.vec3(n, ctx, "spin_axis", f.magnet.spin_axis);
      if (f.magnet.spin_axis.norm() < 1e-12) y.fail(n["spin_axis"], ctx + ".spin_axis", "must not be zero");
      f.state.position = y.vec3(y.require(n, ctx, "position"), ctx + ".position");
      if (y.has(n, "orientation")) {
        const YAML::Node q = n["orientation"];
        const std::vector<double> v = y.numbers(q, ctx + ".orientation", 4);  // world_R_magnet (w, x, y, z)
        const Quat quat(v[0], v[1], v[2], v[3]);
        if (!(std::abs(quat.norm() - 1.0) < 1e-6))
          y.fail(q, ctx + ".orientation", "must be a unit quaternion [w, x, y, z] (|q| = " + num(quat.norm()) + ")");
        f.state.orientation = quat.normalized();
      }
      f.state.spin_angle = y.number(n, ctx, "spin_angle", 0.0);
      f.commanded = y.boolean(n, ctx, "commanded", false);
    } else {
      y.fail(n["type"], ctx + ".type", "unknown field source '" + type + "' (accepted: coils, rotating_dipole)");
    }
    out.push_back(f);
  }
  return out;
}

// lumen: {bore_diameter, polyline: [[x, y, z], ...]} or {bore_diameter, arc: {centre, radius, normal,
//        start_direction, sweep}}
LumenConfig readLumen(const YamlReader& y, const YAML::Node& n) {
  y.requireMap(n, "lumen");
  y.onlyKeys(n, "lumen", {"bore_diameter", "polyline", "arc"});
  LumenConfig l;
  l.present = true;
  l.bore_diameter = y.positive(n, "lumen", "bore_diameter", l.bore_diameter);
  if (y.has(n, "polyline") == y.has(n, "arc"))
    y.fail(n, "lumen", "give its centreline as either 'polyline' (a list of points) or 'arc', not both");
  if (y.has(n, "polyline")) {
    const YAML::Node pl = n["polyline"];
    if (!pl.IsSequence() || pl.size() < 2) y.fail(pl, "lumen.polyline", "must be a list of at least 2 points [x, y, z]");
    l.kind = LumenConfig::Kind::kPolyline;
    for (std::size_t i = 0; i < pl.size(); ++i) l.points.push_back(y.vec3(pl[i], "lumen.polyline[" + std::to_string(i) + "]"));
  } else {
    const YAML::Node a = n["arc"];
    y.requireMap(a, "lumen.arc");
    y.onlyKeys(a, "lumen.arc", {"centre", "radius", "normal", "start_direction", "sweep"});
    l.kind = LumenConfig::Kind::kArc;
    l.arc_centre = y.vec3(y.require(a, "lumen.arc", "centre"), "lumen.arc.centre");
    l.arc_radius = y.requiredPositive(a, "lumen.arc", "radius");
    l.arc_normal = y.vec3(y.require(a, "lumen.arc", "normal"), "lumen.arc.normal");
    l.arc_start_direction = y.vec3(y.require(a, "lumen.arc", "start_direction"), "lumen.arc.start_direction");
    l.arc_sweep = y.requiredPositive(a, "lumen.arc", "sweep");
  }
  try {
    (void)makeLumen(l);
  } catch (const std::invalid_argument& e) {
    y.fail(n, "lumen", e.what());
  }
  return l;
}

}  // namespace

device::Lumen makeLumen(const LumenConfig& l) {
  const double bore_radius = 0.5 * l.bore_diameter;
  if (l.kind == LumenConfig::Kind::kArc)
    return device::Lumen::arc(l.arc_centre, l.arc_radius, l.arc_normal, l.arc_start_direction, l.arc_sweep,
                              bore_radius);
  return device::Lumen::polyline(l.points, bore_radius);
}

DeviceSpec loadDeviceSpec(const std::string& path) { return loadDeviceFile(path); }

void validate(const PlantConfig& c) {
  const std::string where = (c.source_file.empty() ? std::string("plant config") : c.source_file) + ": ";
  auto bad = [&](const std::string& what) { throw ConfigError(where + what); };
  if (!(c.fluid.viscosity > 0)) bad("fluid.viscosity: must be > 0");
  if (!(c.fluid.density >= 0)) bad("fluid.density: must be >= 0");
  if (!c.gravity.allFinite()) bad("gravity: must be finite");
  if (!(c.amplifier.peak_time > 0)) bad("amplifier.peak_time: must be > 0");
  if (c.field_sources.empty()) bad("field_sources: at least one source is required");
  int coil_sources = 0;
  for (std::size_t k = 0; k < c.field_sources.size(); ++k) {
    const FieldSourceConfig& f = c.field_sources[k];
    const std::string ctx = "field_sources[" + std::to_string(k) + "]: ";
    if (f.kind == FieldSourceConfig::Kind::kCoils) {
      ++coil_sources;
      continue;
    }
    const field::DipoleMagnet& m = f.magnet;
    if (!(m.moment > 0) || !std::isfinite(m.moment)) bad(ctx + "moment: must be > 0");
    if (!(m.moment_direction.allFinite() && m.moment_direction.norm() > 1e-12))
      bad(ctx + "moment_direction: must be a non-zero vector");
    if (!(m.spin_axis.allFinite() && m.spin_axis.norm() > 1e-12)) bad(ctx + "spin_axis: must be a non-zero vector");
    if (!f.state.position.allFinite() || !f.state.orientation.coeffs().allFinite() ||
        !(f.state.orientation.norm() > 0.5) || !std::isfinite(f.state.spin_angle))
      bad(ctx + "position, orientation and spin_angle must be finite (orientation a unit quaternion)");
  }
  if (coil_sources > 1) bad("field_sources: the coils may be listed once");
  int commanded = 0;
  for (const FieldSourceConfig& f : c.field_sources)
    commanded += f.kind == FieldSourceConfig::Kind::kRotatingDipole && f.commanded;
  if (commanded > 1)
    bad("field_sources: at most one rotating_dipole may be commanded (rotamag/magnet/command names no magnet)");
  if (!std::isfinite(c.floor.height)) bad("floor.height: must be finite");
  if (c.lumen.present && c.floor.present) bad("lumen: a plant has either a floor or a lumen, not both");
  if (c.container.present) {
    if (!(c.container.min.allFinite() && c.container.max.allFinite())) bad("container: min and max must be finite");
    for (int a = 0; a < 3; ++a)
      if (!(c.container.max[a] > c.container.min[a])) bad("container: max must exceed min on every axis");
    if (c.lumen.present) bad("container: a plant has either a container or a lumen, not both");
    if (c.floor.present && !(c.floor.height >= c.container.min.z() && c.floor.height < c.container.max.z()))
      bad("floor.height: must lie inside the container (container.min z <= height < container.max z)");
  }
  std::unique_ptr<device::Lumen> lumen;
  if (c.lumen.present) {
    try {
      lumen = std::make_unique<device::Lumen>(makeLumen(c.lumen));
    } catch (const std::invalid_argument& e) {
      bad(std::string("lumen: ") + e.what());
    }
  }
  for (int ch = 0; ch < CoilSystem::kChannels; ++ch) {
    const HelmholtzPair& p = c.coils.system.pair(ch);
    const double min_bw = p.resistance / (2.0 * kPi * p.inductance);
    if (!(c.amplifier.current_loop_bandwidth >= min_bw))
      bad("amplifier.current_loop_bandwidth: must be >= R/(2 pi L) = " + num(min_bw) + " Hz of channel " +
          std::to_string(ch) + " (a negative loop gain otherwise)");
    const AmplifierLimits& a = c.coils.amplifiers[ch];
    if (!(a.peak_current >= a.continuous_current && a.continuous_current > 0 && a.supply_voltage > 0))
      bad("coils: amplifier " + std::to_string(ch) + " needs 0 < continuous <= peak current and supply > 0");
  }
  if (c.devices.empty()) bad("devices: at least one device is required");
  std::set<std::string> ids;
  for (const DevicePlacement& d : c.devices) {
    validate(d.spec);
    if (!ids.insert(d.spec.device_id).second) bad("devices: duplicate device_id '" + d.spec.device_id + "'");
    if (!d.initial_position.allFinite()) bad("devices: initial_position of " + d.spec.device_id + " must be finite");
    if (!(d.initial_axis.allFinite() && d.initial_axis.norm() > 1e-12))
      bad("devices: initial_axis of " + d.spec.device_id + " must be a non-zero vector");
    const bool rolling = d.spec.type == DeviceType::kRollingSphere || d.spec.type == DeviceType::kRollingCylinder;
    const double rolling_radius =
        d.spec.type == DeviceType::kRollingSphere ? d.spec.sphere_radius : d.spec.cylinder_radius;
    const bool has_floor = c.floor.present || c.container.present;
    const double floor_z = c.floor.present ? c.floor.height : c.container.min.z();
    if (has_floor && rolling && d.initial_position.z() - rolling_radius < floor_z - 1e-9)
      bad("devices: " + d.spec.device_id + " starts inside the floor (centre z - radius = " +
          num(d.initial_position.z() - rolling_radius) + " m < floor height " + num(floor_z) + " m)");
    if (c.container.present && (d.initial_position.array() < c.container.min.array()).any())
      bad("devices: " + d.spec.device_id + " starts outside the container (initial_position below container.min)");
    if (c.container.present && (d.initial_position.array() > c.container.max.array()).any())
      bad("devices: " + d.spec.device_id + " starts outside the container (initial_position above container.max)");
    if (d.spec.type == DeviceType::kThreadedCapsule && !lumen)
      bad("devices: " + d.spec.device_id + " is a threaded_capsule, which moves only in a lumen (add `lumen:`)");
    if (lumen && (d.spec.type == DeviceType::kThreadedCapsule || d.spec.type == DeviceType::kRollingSphere)) {
      const double radius =
          d.spec.type == DeviceType::kRollingSphere ? d.spec.sphere_radius : 0.5 * d.spec.capsule_diameter;
      const double allowed = lumen->boreRadius() - radius;
      if (!(allowed > 0))
        bad("devices: " + d.spec.device_id + " (radius " + num(radius) + " m) does not fit the lumen's bore (radius " +
            num(lumen->boreRadius()) + " m)");
      const device::LumenPoint lp = lumen->closest(d.initial_position);
      if (lp.distance > allowed + 1e-9)
        bad("devices: " + d.spec.device_id + " starts outside the lumen (centre " + num(lp.distance) +
            " m from the centreline, at most " + num(allowed) + " m)");
      if (d.spec.type == DeviceType::kThreadedCapsule &&
          std::abs(d.initial_axis.normalized().dot(lp.tangent)) < std::cos(kPi / 180.0))
        bad("devices: initial_axis of " + d.spec.device_id +
            " must lie along the lumen's tangent at its position (within 1 degree)");
    }
  }
  const IntegrationConfig& i = c.integration;
  if (!(i.step > 0 && i.step <= 0.01)) bad("integration.step: must be in (0, 0.01] s");
  if (!(i.rtol > 0 && i.rtol < 1e-2)) bad("integration.rtol: must be in (0, 1e-2)");
  if (!(i.atol_position > 0 && i.atol_quaternion > 0 && i.atol_current > 0))
    bad("integration: absolute tolerances must be > 0");
  if (!(c.publish.state_rate >= 100.0 && c.publish.state_rate <= 1.0 / i.step + 1e-9))
    bad("publish.state_rate: must be >= 100 Hz and <= 1/integration.step = " + num(1.0 / i.step) + " Hz");
  if (commanded > 0 &&
      !(c.publish.magnet_state_rate >= 100.0 && c.publish.magnet_state_rate <= 1.0 / i.step + 1e-9))
    bad("publish.magnet_state_rate: must be >= 100 Hz and <= 1/integration.step = " + num(1.0 / i.step) + " Hz");
}

PlantConfig loadPlantConfig(const std::string& path) {
  const YamlReader y(path);
  const YAML::Node root = loadYamlFile(path);
  y.requireMap(root, "");
  y.onlyKeys(root, "",
             {"fluid", "gravity", "coils", "amplifier", "field_sources", "floor", "lumen", "container", "interaction",
              "devices", "integration", "publish", "cameras"});
  PlantConfig c;
  c.source_file = path;

  // fluid and gravity: the common reader (the CLI reads the same keys with it).
  const DeviceEnvironment env = readEnvironment(y, root);
  c.fluid = env.fluid;
  c.gravity = env.gravity;

  if (y.has(root, "coils")) {
    const YAML::Node n = root["coils"];
    if (!n.IsScalar() || n.Scalar().empty()) y.fail(n, "coils", "must be a path to a coils.yaml file");
    c.coils_file = resolveRelative(path, n.Scalar());
    c.coils = loadCoilConfig(c.coils_file);  // throws its own ConfigError naming that file
  }

  const YAML::Node amp = root["amplifier"];
  if (amp.IsDefined() && !amp.IsNull()) {
    y.requireMap(amp, "amplifier");
    y.onlyKeys(amp, "amplifier", {"current_loop_bandwidth", "peak_time", "command_timeout"});
    c.amplifier.current_loop_bandwidth =
        y.positive(amp, "amplifier", "current_loop_bandwidth", c.amplifier.current_loop_bandwidth);
    c.amplifier.peak_time = y.positive(amp, "amplifier", "peak_time", c.amplifier.peak_time);
    c.amplifier.command_timeout = y.number(amp, "amplifier", "command_timeout", c.amplifier.command_timeout, 0.0, 10.0);
  }

  if (y.has(root, "field_sources")) c.field_sources = readFieldSources(y, root["field_sources"]);

  if (y.has(root, "floor")) {
    const YAML::Node n = root["floor"];
    y.requireMap(n, "floor");
    y.onlyKeys(n, "floor", {"height"});
    c.floor.present = true;
    c.floor.height = y.number(n, "floor", "height", 0.0);
  }

  if (y.has(root, "lumen")) c.lumen = readLumen(y, root["lumen"]);

  if (y.has(root, "container")) {
    const YAML::Node n = root["container"];
    y.requireMap(n, "container");
    y.onlyKeys(n, "container", {"min", "max"});
    c.container.present = true;
    c.container.min = y.vec3(y.require(n, "container", "min"), "container.min");
    c.container.max = y.vec3(y.require(n, "container", "max"), "container.max");
    for (int a = 0; a < 3; ++a)
      if (!(c.container.max[a] > c.container.min[a]))
        y.fail(n, "container", "max must exceed min on every axis (axis " + std::to_string(a) + ")");
  }

  if (y.has(root, "interaction")) {
    const YAML::Node n = root["interaction"];
    y.requireMap(n, "interaction");
    y.onlyKeys(n, "interaction", {"magnetic", "contact"});
    c.interaction.magnetic = y.boolean(n, "interaction", "magnetic", c.interaction.magnetic);
    c.interaction.contact = y.boolean(n, "interaction", "contact", c.interaction.contact);
  }

  const YAML::Node devices = y.require(root, "", "devices");
  if (!devices.IsSequence() || devices.size() == 0) y.fail(devices, "devices", "must be a non-empty list");
  for (std::size_t k = 0; k < devices.size(); ++k) {
    const std::string ctx = "devices[" + std::to_string(k) + "]";
    const YAML::Node d = devices[k];
    y.requireMap(d, ctx);
    y.onlyKeys(d, ctx, {"file", "initial_position", "initial_axis", "initial_roll"});
    DevicePlacement placement;
    placement.file = y.requiredNonEmptyString(d, ctx, "file");
    placement.spec = loadDeviceSpec(resolveRelative(path, placement.file));
    placement.initial_position = y.vec3(d, ctx, "initial_position", placement.initial_position);
    placement.initial_axis = y.vec3(d, ctx, "initial_axis", placement.initial_axis);
    if (placement.initial_axis.norm() < 1e-12) y.fail(d["initial_axis"], ctx + ".initial_axis", "must not be zero");
    placement.initial_axis.normalize();
    placement.initial_roll = y.number(d, ctx, "initial_roll", 0.0);
    c.devices.push_back(std::move(placement));
  }

  const YAML::Node integ = root["integration"];
  if (integ.IsDefined() && !integ.IsNull()) {
    y.requireMap(integ, "integration");
    y.onlyKeys(integ, "integration", {"step", "rtol", "atol_position", "atol_quaternion", "atol_current"});
    IntegrationConfig& i = c.integration;
    i.step = y.positive(integ, "integration", "step", i.step);
    i.rtol = y.positive(integ, "integration", "rtol", i.rtol);
    i.atol_position = y.positive(integ, "integration", "atol_position", i.atol_position);
    i.atol_quaternion = y.positive(integ, "integration", "atol_quaternion", i.atol_quaternion);
    i.atol_current = y.positive(integ, "integration", "atol_current", i.atol_current);
  }

  const YAML::Node pub = root["publish"];
  if (pub.IsDefined() && !pub.IsNull()) {
    y.requireMap(pub, "publish");
    y.onlyKeys(pub, "publish", {"state_rate", "magnet_state_rate"});
    c.publish.state_rate = y.positive(pub, "publish", "state_rate", c.publish.state_rate);
    c.publish.magnet_state_rate = y.positive(pub, "publish", "magnet_state_rate", c.publish.magnet_state_rate);
  }

  if (y.has(root, "cameras")) {
    const YAML::Node n = root["cameras"];
    if (!n.IsScalar() || n.Scalar().empty()) y.fail(n, "cameras", "must be a path to a camera rig file (cameras.yaml)");
    c.cameras_file = resolveRelative(path, n.Scalar());
    // The rig itself is parsed and checked against this plant by loadPlantCameras (plant_cameras.h).
    if (!std::ifstream(c.cameras_file)) y.fail(n, "cameras", "cannot open camera rig file '" + c.cameras_file + "'");
  }
  validate(c);
  return c;
}

}  // namespace rotamag::plant
