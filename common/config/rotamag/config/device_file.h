#pragma once
// Device files (deploy/config/devices/*.yaml) -> DeviceDescription: the ONE reader of a device file, shared by the
// plant simulator (rotamag::plant::loadDeviceSpec builds its dynamics from it) and the localization
// (rotamag::camera::loadDeviceGeometry takes the helix and head from it), so both see the same numbers and the
// same errors (docs/decisions.md, "One device-file reader (issue 8)").
//
// Validated on load with YamlReader: unknown keys are errors, and every error is a ConfigError
// "file:line: key: reason". Fluid-independent: viscosity and density are the plant's (plant.yaml); field magnitude
// and step-out limits are the planner's (planner.yaml).
//
// File layout (type helical_swimmer, seed ch.2 fig.2 and sec.4.2-4.3):
//   type: helical_swimmer                  optional, the default; the only device type so far
//   device_id: swimmer1                    1..31 characters (IDL string<32>)
//   helix: {turns, radius, pitch, filament_radius}
//   head: {radius, offset}                 optional (no head: radius 0)
//   magnet: {direction, moment} or {direction, remanence, radius, length}
//   mass, volume, center_of_mass_offset (optional, 0)
//   resistance_model: rft | measured       optional, rft
//   measured: {a11, a22, b11, viscosity}   optional (defaults: the seed's sec.4.3 values)
#include <string>
#include <vector>

#include "rotamag/config/coil_config.h"  // ConfigError
#include "rotamag/util/types.h"

namespace rotamag {

// The `type:` of a device file. Issue 9 adds rolling_sphere and threaded_capsule.
enum class DeviceType { kHelicalSwimmer };

// The name used in device files ("helical_swimmer").
const char* deviceTypeName(DeviceType type);
// Every accepted `type:` value, in file spelling.
std::vector<std::string> acceptedDeviceTypes();

enum class ResistanceModel { kRft, kMeasured };

// The entries of eq 35 the seed measured by sinking/hover experiments (ch.2 sec.4.3), in corn syrup.
struct MeasuredResistance {
  double a11 = 0.42;        // [N s/m]
  double a22 = 4.4;         // [N s/m]
  double b11 = -3.9e-5;     // [N s]
  double viscosity = 2.5;   // [Pa s] of the fluid they were measured in (entries scale linearly with eta)
};

// One device file: type, geometry, magnet, mass and the choice of resistance model. Fluid-independent.
struct DeviceDescription {
  DeviceType type = DeviceType::kHelicalSwimmer;
  std::string device_id;
  std::string source_file;         // the file it was read from ("" when built in code)
  // Helix (seed ch.2 fig.2): right-handed, x_h along the axis, origin O_h at the helix centre.
  double turns = 3.5;              // n
  double helix_radius = 420e-6;    // r_h [m]
  double pitch = 1e-3;             // axial advance per turn [m]; tan(theta) = 2 pi r_h / pitch
  double filament_radius = 0.1e-3; // equivalent round-filament radius for the slender-body drag [m]
  // Spherical head of radius r_m with centre at k = head_offset x_h (eqs 31-34).
  double head_radius = 0.4726e-3;  // [m]
  double head_offset = -2.25e-3;   // signed along x_h [m]; negative = behind O_h (swimming is along +x_h)
  // Magnet at the head centre, dipole fixed in the helix frame.
  Vec3 dipole_direction = Vec3::UnitZ();  // unit, helix frame
  double moment = 5.0e-4;          // |m| [A m^2]
  double mass = 8.9e-6;            // [kg]
  double volume = 1.31e-9;         // displaced volume for buoyancy [m^3]
  double com_offset = 0.0;         // centre of mass less buoyancy along x_h from O_h [m] (weight acts there)
  ResistanceModel resistance_model = ResistanceModel::kRft;
  MeasuredResistance measured;     // used when resistance_model = measured
};

// Reads and validates a device file; throws ConfigError "path:line: key: reason".
DeviceDescription loadDeviceFile(const std::string& path);

// The checks loadDeviceFile ends with, for descriptions built in code (tests, benches); throws ConfigError
// "source_file: key: reason" ("device: ..." without a source file).
void validate(const DeviceDescription& device);

}  // namespace rotamag
