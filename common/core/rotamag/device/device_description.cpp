// validate(DeviceDescription): the checks every device description is held to (from a file or built in code).
#include "rotamag/device/device_description.h"

#include <cmath>
#include <sstream>

#include "rotamag/device/device_types.h"
#include "rotamag/util/config_error.h"

namespace rotamag {
namespace {

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace

void validate(const DeviceDescription& s) {
  const std::string where = (s.source_file.empty() ? std::string("device") : s.source_file) + ": ";
  auto bad = [&](const std::string& what) { throw ConfigError(where + what); };
  if (!device::findDeviceType(s.type))
    bad("type: unsupported device type (accepted: " + device::acceptedDeviceTypeList() + ")");
  if (s.device_id.empty() || s.device_id.size() > 31) bad("device_id: must be 1..31 characters (IDL string<32>)");
  if (s.type == DeviceType::kRollingSphere) {
    if (!(s.sphere_radius > 0) || !std::isfinite(s.sphere_radius)) bad("sphere.radius: must be > 0");
    if (!(s.translation_drag_factor > 0) || !std::isfinite(s.translation_drag_factor))
      bad("drag.translation_factor: must be > 0");
    if (!(s.rotation_drag_factor > 0) || !std::isfinite(s.rotation_drag_factor))
      bad("drag.rotation_factor: must be > 0");
  } else {
    if (!(s.turns > 0)) bad("helix.turns: must be > 0");
    if (!(s.helix_radius > 0)) bad("helix.radius: must be > 0");
    if (!(s.pitch > 0)) bad("helix.pitch: must be > 0");
    if (!(s.filament_radius > 0) || s.filament_radius >= s.helix_radius)
      bad("helix.filament_radius: must be > 0 and smaller than the helix radius (got " + num(s.filament_radius) +
          ")");
    if (!(s.head_radius >= 0)) bad("head.radius: must be >= 0");
    if (!std::isfinite(s.head_offset)) bad("head.offset: must be finite");
    if (s.head_radius > 0 && std::abs(s.head_offset) < s.head_radius)
      bad("head.offset: the head (radius " + num(s.head_radius) + " m) would contain O_h");
  }
  if (!(s.moment > 0) || !std::isfinite(s.moment)) bad("magnet.moment: must be > 0");
  if (std::abs(s.dipole_direction.norm() - 1.0) > 1e-9) bad("magnet.direction: must be a unit vector");
  if (!(s.mass > 0)) bad("mass: must be > 0");
  if (!(s.volume > 0)) bad("volume: must be > 0");
  if (!std::isfinite(s.com_offset)) bad("center_of_mass_offset: must be finite");
  if (s.type == DeviceType::kHelicalSwimmer && s.resistance_model == ResistanceModel::kMeasured) {
    if (!(s.measured.a11 > 0)) bad("measured.a11: must be > 0");
    if (!(s.measured.a22 > 0)) bad("measured.a22: must be > 0");
    if (!std::isfinite(s.measured.b11)) bad("measured.b11: must be finite");
    if (!(s.measured.viscosity > 0)) bad("measured.viscosity: must be > 0");
  }
}

}  // namespace rotamag
