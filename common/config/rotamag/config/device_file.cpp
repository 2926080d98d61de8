// Device files -> DeviceDescription, validated on load (the one reader for the plant and the localization).
#include "rotamag/config/device_file.h"

#include <cmath>
#include <sstream>

#include "rotamag/config/yaml_reader.h"

namespace rotamag {
namespace {

struct TypeName {
  DeviceType type;
  const char* name;
};
// Every device type a file may name. Issue 9: rolling_sphere, threaded_capsule.
constexpr TypeName kDeviceTypes[] = {
    {DeviceType::kHelicalSwimmer, "helical_swimmer"},
};

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

std::string acceptedList() {
  std::string list;
  for (const TypeName& t : kDeviceTypes) list += std::string(list.empty() ? "" : ", ") + t.name;
  return list;
}

DeviceType readType(const YamlReader& y, const YAML::Node& root) {
  if (!y.has(root, "type")) return DeviceType::kHelicalSwimmer;
  const YAML::Node n = root["type"];
  if (!n.IsScalar() || n.Scalar().empty()) y.fail(n, "type", "must be a device type (accepted: " + acceptedList() + ")");
  for (const TypeName& t : kDeviceTypes)
    if (n.Scalar() == t.name) return t.type;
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

}  // namespace

const char* deviceTypeName(DeviceType type) {
  for (const TypeName& t : kDeviceTypes)
    if (t.type == type) return t.name;
  return "unknown";
}

std::vector<std::string> acceptedDeviceTypes() {
  std::vector<std::string> out;
  for (const TypeName& t : kDeviceTypes) out.emplace_back(t.name);
  return out;
}

void validate(const DeviceDescription& s) {
  const std::string where = (s.source_file.empty() ? std::string("device") : s.source_file) + ": ";
  auto bad = [&](const std::string& what) { throw ConfigError(where + what); };
  bool known_type = false;
  for (const TypeName& t : kDeviceTypes) known_type = known_type || t.type == s.type;
  if (!known_type) bad("type: unsupported device type (accepted: " + acceptedList() + ")");
  if (s.device_id.empty() || s.device_id.size() > 31) bad("device_id: must be 1..31 characters (IDL string<32>)");
  if (!(s.turns > 0)) bad("helix.turns: must be > 0");
  if (!(s.helix_radius > 0)) bad("helix.radius: must be > 0");
  if (!(s.pitch > 0)) bad("helix.pitch: must be > 0");
  if (!(s.filament_radius > 0) || s.filament_radius >= s.helix_radius)
    bad("helix.filament_radius: must be > 0 and smaller than the helix radius (got " + num(s.filament_radius) + ")");
  if (!(s.head_radius >= 0)) bad("head.radius: must be >= 0");
  if (!std::isfinite(s.head_offset)) bad("head.offset: must be finite");
  if (s.head_radius > 0 && std::abs(s.head_offset) < s.head_radius)
    bad("head.offset: the head (radius " + num(s.head_radius) + " m) would contain O_h");
  if (!(s.moment > 0) || !std::isfinite(s.moment)) bad("magnet.moment: must be > 0");
  if (std::abs(s.dipole_direction.norm() - 1.0) > 1e-9) bad("magnet.direction: must be a unit vector");
  if (!(s.mass > 0)) bad("mass: must be > 0");
  if (!(s.volume > 0)) bad("volume: must be > 0");
  if (!std::isfinite(s.com_offset)) bad("center_of_mass_offset: must be finite");
  if (s.resistance_model == ResistanceModel::kMeasured) {
    if (!(s.measured.a11 > 0)) bad("measured.a11: must be > 0");
    if (!(s.measured.a22 > 0)) bad("measured.a22: must be > 0");
    if (!std::isfinite(s.measured.b11)) bad("measured.b11: must be finite");
    if (!(s.measured.viscosity > 0)) bad("measured.viscosity: must be > 0");
  }
}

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
  }
  validate(s);
  return s;
}

}  // namespace rotamag
