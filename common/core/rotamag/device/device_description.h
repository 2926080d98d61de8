#pragma once
// What one device file says (deploy/config/devices/*.yaml): type, geometry, magnet, mass, resistance model.
// Fluid-independent. Plain data in the core; the YAML reader is rotamag/config/device_file.h (the one reader for
// every process), the dynamics built from it are rotamag/device/device_model.h.
#include <string>

#include "rotamag/util/types.h"

namespace rotamag {

// The `type:` of a device file; its file spelling and its model factory are in rotamag/device/device_types.h.
// kRollingSphere: the spherical rolling device of seed ch.4 (fig.4(c)); kThreadedCapsule: the threaded capsule of
// ch.4 (fig.4(d)), driven through a lumen. Room for the rolling cylinder (ch.3) and soft-magnetic body (ch.5).
// kRollingCylinder: the rolling devices of ch.3 (fig.4-5).
enum class DeviceType { kHelicalSwimmer, kRollingSphere, kThreadedCapsule, kRollingCylinder };

enum class ResistanceModel { kRft, kMeasured };

// The entries of eq 35 the seed measured by sinking/hover experiments (ch.2 sec.4.3), in corn syrup.
struct MeasuredResistance {
  double a11 = 0.42;        // [N s/m]
  double a22 = 4.4;         // [N s/m]
  double b11 = -3.9e-5;     // [N s]
  double viscosity = 2.5;   // [Pa s] of the fluid they were measured in (entries scale linearly with eta)
};

// One device file: type, geometry, magnet, mass and the choice of resistance model. Fluid-independent.
// The helix and head are also what the cameras see (the localization's device geometry reads them).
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
  // type rolling_sphere (the helix/head/resistance entries above are unused): a sphere of this radius with the
  // magnet (dipole_direction, moment) at its centre, body origin = centre; mass, volume as above (the reader sets
  // volume = 4/3 pi r^3). Stokes drag 6 pi eta r and 8 pi eta r^3 times these factors (>= 1 near a wall).
  double sphere_radius = 0.0;             // [m]
  double translation_drag_factor = 1.0;   // [-]
  double rotation_drag_factor = 1.0;      // [-]
  // type threaded_capsule (seed ch.4 fig.4(d); the helix/head/sphere entries above are unused): a capsule (cylinder
  // with hemispherical ends) of this outer (thread-crest) diameter and length along x_b, body origin = its centre =
  // the magnet's centre; a screw thread of this pitch and depth on it; the wall friction of the lumen it moves in
  // (docs/physics.md "Threaded capsule in a lumen"): the rotational drag c of ch.4 eq 18 and the thread's slip,
  // both at the reference load (the capsule's own weight), with this fraction of the friction proportional to the
  // contact normal force (the rest is the lubricant film's, load-independent).
  double capsule_length = 0.0;            // end to end [m]
  double capsule_diameter = 0.0;          // over the thread crests [m]
  double thread_pitch = 0.0;              // axial advance per turn [m]
  double thread_depth = 0.0;              // crest to root [m]
  int thread_handedness = 1;              // +1 right-handed (spin about +x_b advances along +x_b), -1 left
  double rotational_drag = 0.0;           // c [N m s]: axial torque / spin rate while advancing freely
  double thread_anisotropy = 0.0;         // wall friction along the thread / across it, in (0, 1) (0 = no slip)
  double axial_drag = 0.0;                // axial friction of the capsule body besides the thread [N s/m], >= 0
  double friction_load_fraction = 0.0;    // part of the friction proportional to the normal force, in [0, 1)
  // type rolling_cylinder (seed ch.3 fig.4-5; rotamag/device/rolling_cylinder.h): a cylinder of this radius and
  // length along x_b, the magnet at its centre (dipole perpendicular to x_b); rotational_drag above is its c of
  // ch.3 eq 3 while rolling on the floor, and it advances this far per revolution (rolling with slip);
  // translation/rotation_drag_factor scale the Stokes drag of the equal-volume sphere.
  double cylinder_radius = 0.0;           // a [m]
  double cylinder_length = 0.0;           // L [m]
  double distance_per_revolution = 0.0;   // [m], in (0, 2 pi a)
};

// The checks a device file is held to, for descriptions from a file or built in code (tests, benches); throws
// ConfigError "source_file: key: reason" ("device: ..." without a source file).
void validate(const DeviceDescription& device);

}  // namespace rotamag
