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
  if (s.type == DeviceType::kThreadedCapsule) {
    auto positive = [&](double v, const char* key) {
      if (!(v > 0) || !std::isfinite(v)) bad(std::string(key) + ": must be > 0");
    };
    positive(s.capsule_length, "capsule.length");
    positive(s.capsule_diameter, "capsule.diameter");
    positive(s.thread_pitch, "thread.pitch");
    positive(s.thread_depth, "thread.depth");
    if (!(s.thread_depth < 0.5 * s.capsule_diameter))
      bad("thread.depth: must be smaller than the capsule radius (got " + num(s.thread_depth) + " m)");
    if (!(s.capsule_length >= s.capsule_diameter - 2.0 * s.thread_depth))
      bad("capsule.length: must be >= the root diameter (hemispherical ends of the root radius)");
    if (s.thread_handedness != 1 && s.thread_handedness != -1) bad("thread.handedness: must be right or left");
    positive(s.rotational_drag, "friction.rotational_drag");
    if (!(s.thread_anisotropy > 0 && s.thread_anisotropy < 1))
      bad("friction.thread_anisotropy: must be in (0, 1) (friction along the thread / across it)");
    if (!(s.axial_drag >= 0) || !std::isfinite(s.axial_drag)) bad("friction.axial_drag: must be >= 0");
    if (!(s.friction_load_fraction >= 0 && s.friction_load_fraction < 1))
      bad("friction.load_fraction: must be in [0, 1)");
    if (std::abs(s.dipole_direction.x()) > 1e-9)
      bad("magnet.direction: must be perpendicular to the capsule axis x_b (seed ch.4 sec.III)");
  } else if (s.type == DeviceType::kRollingCylinder) {
    if (!(s.cylinder_radius > 0) || !std::isfinite(s.cylinder_radius)) bad("cylinder.diameter: must be > 0");
    if (!(s.cylinder_length > 0) || !std::isfinite(s.cylinder_length)) bad("cylinder.length: must be > 0");
    if (!(s.rotational_drag > 0) || !std::isfinite(s.rotational_drag)) bad("drag.rotational_drag: must be > 0");
    if (!(s.distance_per_revolution > 0 && s.distance_per_revolution < 2.0 * kPi * s.cylinder_radius))
      bad("drag.distance_per_revolution: must be in (0, 2 pi a) = (0, " + num(2.0 * kPi * s.cylinder_radius) +
          ") m (rolling with slip)");
    if (!(s.translation_drag_factor > 0) || !std::isfinite(s.translation_drag_factor))
      bad("drag.translation_factor: must be > 0");
    if (!(s.rotation_drag_factor > 0) || !std::isfinite(s.rotation_drag_factor))
      bad("drag.rotation_factor: must be > 0");
    if (std::abs(s.dipole_direction.x()) > 1e-9)
      bad("magnet.direction: must be perpendicular to the cylinder axis x_b (seed ch.3: polarized perpendicular "
          "to the device's longitudinal axis)");
  } else if (s.type == DeviceType::kRollingSphere) {
    if (!(s.sphere_radius > 0) || !std::isfinite(s.sphere_radius)) bad("sphere.radius: must be > 0");
    if (!(s.translation_drag_factor > 0) || !std::isfinite(s.translation_drag_factor))
      bad("drag.translation_factor: must be > 0");
    if (!(s.rotation_drag_factor > 0) || !std::isfinite(s.rotation_drag_factor))
      bad("drag.rotation_factor: must be > 0");
  } else {
    // Bounded: the RFT quadrature takes panels per quarter turn, an int (turns 1e14 overflowed it, UB: found by
    // tests/fuzz device).
    if (!(s.turns > 0) || !(s.turns <= 1000)) bad("helix.turns: must be in (0, 1000]");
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
