#pragma once
// Plant simulator configuration: deploy/config/plant.yaml (fluid, gravity, coils, amplifier dynamics, field sources,
// devices, integration, publishing, cameras) and the device files it lists (deploy/config/devices/*.yaml, read by
// rotamag::loadDeviceFile in common/config). Validated on load; every error is a rotamag::ConfigError naming the
// file, the key and the reason.
#include <string>
#include <vector>

#include "rotamag/config/coil_config.h"
#include "rotamag/config/device_file.h"
#include "rotamag/device/lumen.h"
#include "rotamag/field/field_source.h"
#include "rotamag/util/types.h"

namespace rotamag::plant {

// The fluid (seed ch.2 sec.4.2: corn syrup) is the core's (rotamag/device/device_model.h), read by the common
// readEnvironment (rotamag/config/environment_file.h).
using FluidConfig = ::rotamag::FluidConfig;

// A device file is read by the one reader in common/ (rotamag/config/device_file.h), shared with the localization;
// the plant's names for it are aliases, so DeviceSpec, ResistanceModel::kMeasured, loadDeviceSpec and
// validate(DeviceSpec) keep working.
using ResistanceModel = ::rotamag::ResistanceModel;
using MeasuredResistance = ::rotamag::MeasuredResistance;
using DeviceSpec = ::rotamag::DeviceDescription;

struct DevicePlacement {
  std::string file;                // as written in plant.yaml
  DeviceSpec spec;
  Vec3 initial_position = Vec3::Zero();  // O_h in world [m]
  Vec3 initial_axis = Vec3::UnitZ();     // x_h in world (normalised on load)
  double initial_roll = 0.0;             // rotation about x_h after aligning it [rad]
};

// Current-mode servo of each amplifier channel (AMC S16A8, seed ch.2 sec.4.1). The current and voltage
// limits themselves come from the coil configuration (AmplifierLimits).
struct AmplifierDynamics {
  double current_loop_bandwidth = 2000.0;  // [Hz] closed-loop bandwidth (R + Kp)/(2 pi L)
  double peak_time = 2.0;                  // [s] time at peak current before the i^2 t foldback (S16A8: 2 s)
  // The amplifiers' own watchdog (issue 12): no coil command for this long -> outputs to zero, even while the
  // drive process is frozen and a streamed schedule would still play. 0 = off (the default: tests of the drive's
  // own watchdog need it off). A real rig gets it from its hardware (docs/drive.md "Amplifier-side watchdog").
  double command_timeout = 0.0;            // [s]
};

// One entry of `field_sources:` (docs/decisions.md, "Field sources and device types (issue 9)"). Absent = the coils
// alone, as before. `coils` is the amplifier-driven coil system of `coils:`; `rotating_dipole` is an actuator magnet
// (seed ch.4) at a fixed pose and spin angle, or, with `commanded: true` (at most one), following
// rotamag/magnet/command from that pose (docs/decisions.md "The magnet in the plant (issue 9)").
struct FieldSourceConfig {
  enum class Kind { kCoils, kRotatingDipole };
  Kind kind = Kind::kCoils;
  field::DipoleMagnet magnet;  // kRotatingDipole
  field::DipoleState state;    // kRotatingDipole: fixed pose and spin angle (the start pose when commanded)
  bool commanded = false;      // kRotatingDipole: follows the magnet commands
};

// Optional horizontal floor z = height (normal +z): devices with a contact model (rolling_sphere) rest and roll on
// it; the helical swimmer's motion ignores it.
struct FloorConfig {
  bool present = false;
  double height = 0.0;  // [m]
};

// Optional lumen (seed ch.4 sec.III: a PVC tube of 22.2 mm bore, straight for fig.6-7, curved for fig.8) the devices
// move in: its wall is their support (threaded_capsule: required; rolling_sphere: rolls on the wall; the helical
// swimmer ignores it). A centreline polyline or circular arc (world [m]); exclusive with `floor:`.
struct LumenConfig {
  enum class Kind { kPolyline, kArc };
  bool present = false;
  Kind kind = Kind::kPolyline;
  double bore_diameter = 22.2e-3;       // [m]
  std::vector<Vec3> points;             // kPolyline: >= 2 centreline points
  Vec3 arc_centre = Vec3::Zero();       // kArc: x(phi) = centre + radius (cos phi u + sin phi (n x u)),
  double arc_radius = 0.0;              //       phi in [0, sweep], n = normal, u = start_direction
  Vec3 arc_normal = Vec3::UnitZ();
  Vec3 arc_start_direction = Vec3::UnitX();
  double arc_sweep = 0.0;               // [rad]
};
// The geometry of a present lumen; throws std::invalid_argument for a bad one.
device::Lumen makeLumen(const LumenConfig& lumen);

// Optional container (the vial or tank): an axis-aligned box whose six faces are walls for every device type
// (frictionless unilateral contact of the devices' hulls, rotamag/contact/contact_solver.h). Without `floor:`, its
// bottom face is also the floor rolling devices roll on. docs/plant.md "Container and contact".
struct ContainerConfig {
  bool present = false;
  Vec3 min = Vec3::Zero();  // [m]
  Vec3 max = Vec3::Zero();  // [m]
};

// Between devices (docs/plant.md "Several devices"): the dipole-dipole field of each device's magnet at the others'
// (force and torque; on by default) and contact between their hulls (they never pass through each other). The
// switches exist for tests that isolate one device.
struct InteractionConfig {
  bool magnetic = true;
  bool contact = true;
};

struct IntegrationConfig {
  double step = 1e-3;         // [s] input sampling / output interval; CVODE steps adaptively inside it
  double rtol = 1e-6;         // CVODE relative tolerance
  double atol_position = 1e-10;   // [m]
  double atol_quaternion = 1e-8;  // [-]
  double atol_current = 1e-6;     // [A]
};

struct PublishConfig {
  double state_rate = 200.0;         // [Hz] coil state and ground truth
  double magnet_state_rate = 200.0;  // [Hz] rotamag/magnet/state (only with a commanded rotating_dipole)
};

struct PlantConfig {
  std::string source_file;
  FluidConfig fluid;
  Vec3 gravity = Vec3(0.0, 0.0, -kStandardGravity);  // [m/s^2]
  std::string coils_file;      // resolved path; empty = defaultCoilConfig()
  CoilConfig coils = defaultCoilConfig();
  AmplifierDynamics amplifier;
  std::vector<FieldSourceConfig> field_sources{FieldSourceConfig{}};  // default: the coils
  FloorConfig floor;
  LumenConfig lumen;
  ContainerConfig container;
  InteractionConfig interaction;
  std::vector<DevicePlacement> devices;
  IntegrationConfig integration;
  PublishConfig publish;
  // Camera rig the plant renders and publishes (cameras.yaml, read by rotamag::camera::loadCameraRig in the DDS
  // adapter, which keeps this library free of OpenCV); resolved path, empty = no cameras.
  std::string cameras_file;
};

PlantConfig loadPlantConfig(const std::string& path);
// rotamag::loadDeviceFile under the plant's name.
DeviceSpec loadDeviceSpec(const std::string& path);

// Validation shared by the loaders and by code that builds configurations directly (tests, benches).
// validate(DeviceSpec) is rotamag::validate(DeviceDescription) (a using-declaration, so unqualified calls that also
// find it by argument-dependent lookup are not ambiguous).
using ::rotamag::validate;
void validate(const PlantConfig& config);

}  // namespace rotamag::plant
