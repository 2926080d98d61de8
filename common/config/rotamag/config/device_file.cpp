// Device files -> DeviceDescription, validated on load (the one reader for the plant and the localization).
#include "rotamag/config/device_file.h"

#include <algorithm>
#include <cmath>

#include "rotamag/config/yaml_reader.h"

namespace rotamag {
namespace {

std::string acceptedList() { return device::acceptedDeviceTypeList(); }

DeviceType readType(const YamlReader& y, const YAML::Node& root) {
  if (!y.has(root, "type")) return DeviceType::kHelicalSwimmer;
  const YAML::Node n = root["type"];
  if (!n.IsScalar() || n.Scalar().empty()) y.fail(n, "type", "must be a device type (accepted: " + acceptedList() + ")");
  // The names come from the device-type registry (rotamag/device/device_types.h).
  if (const device::DeviceTypeEntry* t = device::findDeviceType(n.Scalar())) return t->type;
  y.fail(n, "type", "unsupported device type '" + n.Scalar() + "' (accepted: " + acceptedList() + ")");
}

void readMagnet(const YamlReader& y, const YAML::Node& n, DeviceDescription& s) {
  y.requireMap(n, "magnet");
  y.onlyKeys(n, "magnet", {"direction", "moment", "remanence", "radius", "length"});
  s.dipole_direction = y.vec3(n, "magnet", "direction", s.dipole_direction);
  if (s.dipole_direction.norm() < 1e-12) y.fail(n["direction"], "magnet.direction", "must not be the zero vector");
  s.dipole_direction.normalize();
  const bool has_moment = y.has(n, "moment");
  const bool has_geometry = y.has(n, "remanence") || y.has(n, "radius") || y.has(n, "length");
  if (has_moment && has_geometry)
    y.fail(n, "magnet", "give either 'moment' or 'remanence' + 'radius' + 'length', not both");
  if (has_moment) {
    s.moment = y.requiredPositive(n, "magnet", "moment");
  } else if (has_geometry) {
    // Uniformly magnetised cylinder: m = Br V / mu0.
    const double br = y.requiredPositive(n, "magnet", "remanence");
    const double r = y.requiredPositive(n, "magnet", "radius");
    const double len = y.requiredPositive(n, "magnet", "length");
    s.moment = br * kPi * r * r * len / kMu0;
  } else {
    y.fail(n, "magnet", "needs 'moment' [A m^2] or 'remanence' [T] + 'radius' [m] + 'length' [m]");
  }
}

// type: helical_swimmer (seed ch.2 fig.2, sec.4.2-4.3).
void readHelicalSwimmer(const YamlReader& y, const YAML::Node& root, DeviceDescription& s) {
  y.onlyKeys(root, "", {"type", "device_id", "helix", "head", "magnet", "mass", "volume", "center_of_mass_offset",
                        "resistance_model", "measured"});
  s.device_id = y.requiredNonEmptyString(root, "", "device_id");

  const YAML::Node helix = y.require(root, "", "helix");
  y.requireMap(helix, "helix");
  y.onlyKeys(helix, "helix", {"turns", "radius", "pitch", "filament_radius"});
  s.turns = y.requiredPositive(helix, "helix", "turns");
  s.helix_radius = y.requiredPositive(helix, "helix", "radius");
  s.pitch = y.requiredPositive(helix, "helix", "pitch");
  s.filament_radius = y.requiredPositive(helix, "helix", "filament_radius");

  if (y.has(root, "head")) {
    const YAML::Node head = root["head"];
    y.requireMap(head, "head");
    y.onlyKeys(head, "head", {"radius", "offset"});
    s.head_radius = y.requiredPositive(head, "head", "radius");
    s.head_offset = y.requiredNumber(head, "head", "offset");
  } else {
    s.head_radius = 0.0;
    s.head_offset = 0.0;
  }

  readMagnet(y, y.require(root, "", "magnet"), s);
  s.mass = y.requiredPositive(root, "", "mass");
  s.volume = y.requiredPositive(root, "", "volume");
  s.com_offset = y.number(root, "", "center_of_mass_offset", 0.0);

  const std::string model =
      y.has(root, "resistance_model") ? y.requiredNonEmptyString(root, "", "resistance_model") : "rft";
  if (model == "rft") {
    s.resistance_model = ResistanceModel::kRft;
  } else if (model == "measured") {
    s.resistance_model = ResistanceModel::kMeasured;
  } else {
    y.fail(root["resistance_model"], "resistance_model", "must be 'rft' or 'measured' (got '" + model + "')");
  }
  if (y.has(root, "measured")) {
    const YAML::Node measured = root["measured"];
    y.requireMap(measured, "measured");
    y.onlyKeys(measured, "measured", {"a11", "a22", "b11", "viscosity"});
    s.measured.a11 = y.positive(measured, "measured", "a11", s.measured.a11);
    s.measured.a22 = y.positive(measured, "measured", "a22", s.measured.a22);
    s.measured.b11 = y.number(measured, "measured", "b11", s.measured.b11);
    s.measured.viscosity = y.positive(measured, "measured", "viscosity", s.measured.viscosity);
  }
}

// type: rolling_sphere (seed ch.4 fig.4(c)): a sphere with the magnet at its centre.
void readRollingSphere(const YamlReader& y, const YAML::Node& root, DeviceDescription& s) {
  y.onlyKeys(root, "", {"type", "device_id", "sphere", "magnet", "mass", "density", "drag"});
  s.device_id = y.requiredNonEmptyString(root, "", "device_id");
  const YAML::Node sphere = y.require(root, "", "sphere");
  y.requireMap(sphere, "sphere");
  y.onlyKeys(sphere, "sphere", {"radius"});
  s.sphere_radius = y.requiredPositive(sphere, "sphere", "radius");
  s.volume = 4.0 / 3.0 * kPi * s.sphere_radius * s.sphere_radius * s.sphere_radius;
  readMagnet(y, y.require(root, "", "magnet"), s);
  // The whole body (shell + magnet): its mass, or its mean density.
  if (y.has(root, "mass") == y.has(root, "density"))
    y.fail(root, "mass", "give either 'mass' [kg] or 'density' [kg/m^3] (mean density of the sphere), not both");
  s.mass = y.has(root, "mass") ? y.requiredPositive(root, "", "mass")
                               : y.requiredPositive(root, "", "density") * s.volume;
  // Stokes drag multipliers for the nearby floor (Goldman-Cox-Brenner grow as ln(r / gap)); default 1 = unbounded.
  if (y.has(root, "drag")) {
    const YAML::Node drag = root["drag"];
    y.requireMap(drag, "drag");
    y.onlyKeys(drag, "drag", {"translation_factor", "rotation_factor"});
    s.translation_drag_factor = y.positive(drag, "drag", "translation_factor", 1.0);
    s.rotation_drag_factor = y.positive(drag, "drag", "rotation_factor", 1.0);
  }
  // Unused helix/head entries: none (head radius 0), so nothing helical is reported for a sphere.
  s.turns = 0.0;
  s.head_radius = 0.0;
  s.head_offset = 0.0;
}

// type: rolling_cylinder (seed ch.3 fig.4-5): a cylinder with the magnet at its centre, rolling with slip.
void readRollingCylinder(const YamlReader& y, const YAML::Node& root, DeviceDescription& s) {
  y.onlyKeys(root, "", {"type", "device_id", "cylinder", "magnet", "mass", "density", "drag"});
  s.device_id = y.requiredNonEmptyString(root, "", "device_id");
  const YAML::Node cyl = y.require(root, "", "cylinder");
  y.requireMap(cyl, "cylinder");
  y.onlyKeys(cyl, "cylinder", {"diameter", "length"});
  s.cylinder_radius = 0.5 * y.requiredPositive(cyl, "cylinder", "diameter");
  s.cylinder_length = y.requiredPositive(cyl, "cylinder", "length");
  s.volume = kPi * s.cylinder_radius * s.cylinder_radius * s.cylinder_length;
  readMagnet(y, y.require(root, "", "magnet"), s);
  if (std::abs(s.dipole_direction.x()) > 1e-9)
    y.fail(root["magnet"]["direction"], "magnet.direction",
           "must be perpendicular to the cylinder axis x_b (seed ch.3), e.g. [0, 0, 1]");
  if (y.has(root, "mass") == y.has(root, "density"))
    y.fail(root, "mass", "give either 'mass' [kg] or 'density' [kg/m^3] (mean density of the device), not both");
  s.mass = y.has(root, "mass") ? y.requiredPositive(root, "", "mass")
                               : y.requiredPositive(root, "", "density") * s.volume;
  const YAML::Node drag = y.require(root, "", "drag");
  y.requireMap(drag, "drag");
  y.onlyKeys(drag, "drag", {"rotational_drag", "distance_per_revolution", "translation_factor", "rotation_factor"});
  s.rotational_drag = y.requiredPositive(drag, "drag", "rotational_drag");
  s.distance_per_revolution = y.requiredPositive(drag, "drag", "distance_per_revolution");
  s.translation_drag_factor = y.positive(drag, "drag", "translation_factor", 1.0);
  s.rotation_drag_factor = y.positive(drag, "drag", "rotation_factor", 1.0);
  s.turns = 0.0;  // the helix/head entries are the swimmer's
  s.head_radius = 0.0;
  s.head_offset = 0.0;
}

// type: threaded_capsule (seed ch.4 fig.4(d)): a threaded capsule with the magnet at its centre, in a lumen.
void readThreadedCapsule(const YamlReader& y, const YAML::Node& root, DeviceDescription& s) {
  y.onlyKeys(root, "", {"type", "device_id", "capsule", "thread", "magnet", "mass", "friction"});
  s.device_id = y.requiredNonEmptyString(root, "", "device_id");
  const YAML::Node capsule = y.require(root, "", "capsule");
  y.requireMap(capsule, "capsule");
  y.onlyKeys(capsule, "capsule", {"length", "diameter"});
  s.capsule_length = y.requiredPositive(capsule, "capsule", "length");
  s.capsule_diameter = y.requiredPositive(capsule, "capsule", "diameter");
  const YAML::Node thread = y.require(root, "", "thread");
  y.requireMap(thread, "thread");
  y.onlyKeys(thread, "thread", {"pitch", "depth", "handedness"});
  s.thread_pitch = y.requiredPositive(thread, "thread", "pitch");
  s.thread_depth = y.requiredPositive(thread, "thread", "depth");
  const std::string hand = y.string(thread, "thread", "handedness", "right");
  if (hand == "right") {
    s.thread_handedness = 1;
  } else if (hand == "left") {
    s.thread_handedness = -1;
  } else {
    y.fail(thread["handedness"], "thread.handedness", "must be 'right' or 'left' (got '" + hand + "')");
  }
  if (!(s.thread_depth < 0.5 * s.capsule_diameter))
    y.fail(thread["depth"], "thread.depth", "must be smaller than the capsule radius");
  readMagnet(y, y.require(root, "", "magnet"), s);
  if (std::abs(s.dipole_direction.x()) > 1e-9)
    y.fail(root["magnet"]["direction"], "magnet.direction",
           "must be perpendicular to the capsule axis x_b (seed ch.4 sec.III), e.g. [0, 0, 1]");
  s.mass = y.requiredPositive(root, "", "mass");
  // Displaced volume of the root cylinder with hemispherical ends (unused by the dry lumen's physics; reported).
  const double r = 0.5 * s.capsule_diameter - s.thread_depth;
  s.volume = kPi * r * r * std::max(0.0, s.capsule_length - 2.0 * r) + 4.0 / 3.0 * kPi * r * r * r;
  const YAML::Node friction = y.require(root, "", "friction");
  y.requireMap(friction, "friction");
  y.onlyKeys(friction, "friction", {"rotational_drag", "thread_anisotropy", "axial_drag", "load_fraction"});
  s.rotational_drag = y.requiredPositive(friction, "friction", "rotational_drag");
  s.thread_anisotropy = y.requiredPositive(friction, "friction", "thread_anisotropy");
  if (!(s.thread_anisotropy < 1.0))
    y.fail(friction["thread_anisotropy"], "friction.thread_anisotropy", "must be < 1 (friction along / across the thread)");
  s.axial_drag = y.number(friction, "friction", "axial_drag", 0.0, 0.0);
  s.friction_load_fraction = y.number(friction, "friction", "load_fraction", 0.0, 0.0, 0.999999);
  s.turns = 0.0;  // the helix/head entries are the swimmer's
  s.head_radius = 0.0;
  s.head_offset = 0.0;
}

}  // namespace

DeviceDescription loadDeviceFile(const std::string& path) {
  const YamlReader y(path);
  const YAML::Node root = loadYamlFile(path);
  y.requireMap(root, "");
  DeviceDescription s;
  s.source_file = path;
  // The type decides which keys the file may have, so it is read first: a rolling sphere's file is reported as an
  // unsupported type, not as a list of unknown helix keys.
  s.type = readType(y, root);
  switch (s.type) {
    case DeviceType::kHelicalSwimmer:
      readHelicalSwimmer(y, root, s);
      break;
    case DeviceType::kRollingSphere:
      readRollingSphere(y, root, s);
      break;
    case DeviceType::kThreadedCapsule:
      readThreadedCapsule(y, root, s);
      break;
    case DeviceType::kRollingCylinder:
      readRollingCylinder(y, root, s);
      break;
  }
  validate(s);
  return s;
}

}  // namespace rotamag
