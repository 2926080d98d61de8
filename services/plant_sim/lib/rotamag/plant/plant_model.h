#pragma once
// The simulated physical world as one const model: three amplifier channels on the Helmholtz pairs
// (RL circuits, seed ch.2 sec.4.1, Table 1), the applied field and gradient at each magnet summed over the field
// sources (the coils, exact loop field, fed by the amplifier currents; rotating dipoles, seed ch.4 eq 3, one of them
// possibly following the magnet commands at the integration time), and each
// device's low-Reynolds-number 6-DOF motion (its device type's mobility, e.g. seed ch.2 eq 35 inverted). The right-hand side is
// allocation-free and writes its intermediate results into a caller-owned workspace.
//
// State vector y (all SI):
//   y[0..2]            coil currents i_x, i_y, i_z [A]
//   per device k, at 3 + 7k:
//     [0..2]           O_h in world [m] (a rolling sphere: its centre)
//     [3..6]           world_R_helix as a quaternion (w, x, y, z) (world_R_body)
// The commanded magnet is not integrated: the arm and spin motor are ideal followers (MagnetInput).
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "rotamag/config/coil_config.h"
#include "rotamag/contact/contact_hull.h"
#include "rotamag/contact/contact_solver.h"
#include "rotamag/contact/container.h"
#include "rotamag/device/device_model.h"
#include "rotamag/drive_core/schedule_playback.h"
#include "rotamag/device/helical_swimmer.h"
#include "rotamag/field/field_source.h"
#include "rotamag/plant/amplifier.h"
#include "rotamag/plant/plant_config.h"

namespace rotamag::plant {

// The last magnet command as the plant applies it (rotamag/magnet/command, idl/magnet.idl). The arm and the spin
// motor are ideal followers: the magnet is at `position`, `orientation`, and its spin angle at model time t is
// spin_angle + spin_rate (t - t_sample), extrapolated for at most kMaxCommandExtrapolation and then held (as the
// coil commands). Without a command: the configured pose, zero spin rate.
struct MagnetInput {
  Vec3 position = Vec3::Zero();          // magnet centre, world [m]
  Quat orientation = Quat::Identity();   // world_R_magnet (unit)
  double spin_angle = 0.0;               // [rad] at t_sample
  double spin_rate = 0.0;                // [rad/s]
  double t_sample = 0.0;                 // model time the command applies from [s]
  bool enabled = true;                   // false: held where it was, not spinning
  bool received = false;                 // a command has been applied
  // Streamed command (docs/drive.md "Streamed output"): played from schedule->start = t_sample (outputs as in the
  // motor drive: 0..2 position, 3..6 orientation w x y z, 7 spin angle); past its end `safe` (to the retract point,
  // orientation held, spinning on at the last rate), flagged stale. Null: the plain command above.
  std::shared_ptr<const drive::OutputSchedule> schedule;
  drive::SafeOutputs safe;
};

// The commanded magnet's state at model time t (what the RHS and the magnet-state output use).
struct MagnetSnapshot {
  field::DipoleState state;              // pose and spin angle at t
  double spin_rate = 0.0;                // [rad/s]: 0 when disabled or once the extrapolation is held
  bool stale = false;                    // the last command is older than kMaxCommandExtrapolation (held), or
                                         // its schedule ran out (safe motion)
};
MagnetSnapshot magnetAt(const MagnetInput& in, double t);

// MagnetState.fault_flags of the plant's magnet (idl/magnet.idl), OR over the interval since the previous sample.
enum MagnetFaultFlag : uint32_t {
  kMagnetDisabled = 1u << 0,         // the last command had enabled = false: held, not spinning
  kMagnetCommandStale = 1u << 1,     // no command for more than kMaxCommandExtrapolation: spin angle held
  kMagnetCommandRejected = 1u << 2,  // a magnet command was rejected (non-finite, not a unit quaternion)
};

// The streamed coil command the amplifiers play (idl/coil.idl CoilCommand.schedule): samples from model time
// schedule.start (when the command was applied), cubic Hermite between them; past the last sample every channel
// ramps to 0 A over its safe ramp time (kFaultCommandExpired).
struct CoilSchedule {
  bool active = false;            // false: the plain command (ChannelCommand) applies
  drive::OutputSchedule schedule;
  drive::SafeOutputs safe;
};
// The references (current, rate) the schedule gives at time t, as commands of age 0; returns the phase.
drive::PlaybackPhase playCoilSchedule(const CoilSchedule& s, double t,
                                      std::array<ChannelCommand, CoilSystem::kChannels>& out);

// Inputs held between integration steps.
struct PlantInputs {
  std::array<ChannelCommand, CoilSystem::kChannels> command{};
  CoilSchedule schedule;                                         // when active, replaces `command`
  bool enabled = true;                                           // false: currents commanded to zero
  std::array<double, CoilSystem::kChannels> current_limit{16.0, 16.0, 16.0};  // active i_ref limit [A] (i^2 t)
  MagnetInput magnet;                                            // used when the plant has a commanded magnet
};

// What the right-hand side computed for one device (world frame).
struct DeviceOutputs {
  Vec3 velocity = Vec3::Zero();          // of O_h [m/s]
  Vec3 angular_velocity = Vec3::Zero();  // [rad/s]
  Vec3 magnetic_torque = Vec3::Zero();   // m x B, the magnetic couple on the magnet [N m]
  Vec3 magnetic_force = Vec3::Zero();    // grad(m . B) at the magnet centre [N]
  Vec3 field = Vec3::Zero();             // B at the magnet centre [T]
  Vec3 magnet_position = Vec3::Zero();   // [m]
  bool on_floor = false;                 // resting on its support: the floor, or the lumen's wall (types with a
                                         // contact model)
  Vec3 contact_force = Vec3::Zero();     // sum of the container's and the other devices' contact forces [N]
};

// Mutable scratch of one evaluation; sized once by PlantModel::makeWorkspace().
struct PlantWorkspace {
  std::array<ServoOutput, CoilSystem::kChannels> servo{};
  std::vector<DeviceOutputs> devices;
  field::FieldSourceSet sources;  // the configured sources; their state (coil currents) is set per evaluation
  int coil_source = -1;           // index of the CoilFieldSource in `sources`, -1 if the coils apply no field
  int magnet_source = -1;         // index of the commanded RotatingDipoleSource, -1 if none
  // Per device: pose and the loads before contact; the hulls and contacts of this evaluation.
  std::vector<Mat3> R;
  std::vector<Vec3> magnet_moment;             // world [A m^2]
  std::vector<contact::BodyLoad> loads;
  std::vector<contact::WorldCapsule> hulls;
  std::vector<contact::Contact> contacts;
  contact::ContactSolver solver;
  int active_contacts = 0;                     // contacts carrying a force in this evaluation
};

class PlantModel {
 public:
  static constexpr int kChannels = CoilSystem::kChannels;
  static constexpr int kDeviceStates = 7;
  // Drift of |q| is pulled back by -lambda (|q|^2 - 1) q (Baumgarte); the stepper also renormalises.
  static constexpr double kQuaternionStabilization = 10.0;  // [1/s]

  explicit PlantModel(PlantConfig config);

  const PlantConfig& config() const { return config_; }
  const CoilSystem& coils() const { return config_.coils.system; }
  const AmplifierChannel& amplifier(int channel) const { return amplifiers_[channel]; }
  // The amplifiers' own watchdog (amplifier.command_timeout): the model time it trips at under `in` (the last
  // command's arrival + the timeout; +inf when off), and whether it has at t. Tripped, the servos are disabled.
  double amplifierWatchdogTrip(const PlantInputs& in) const;
  bool amplifierWatchdogTripped(const PlantInputs& in, double t) const { return t >= amplifierWatchdogTrip(in); }
  int deviceCount() const { return static_cast<int>(devices_.size()); }
  // Device k's model (its type's dynamics, step-out, planner inverse, appearance).
  const device::DeviceModel& device(int k) const { return *devices_[k]; }
  // Device k as a helical swimmer (reports, tests); throws std::logic_error if it is of another type.
  const device::HelicalSwimmerModel& swimmer(int k) const;
  int deviceIndex(const std::string& device_id) const;  // -1 if unknown

  int stateSize() const { return kChannels + kDeviceStates * deviceCount(); }
  static int deviceOffset(int k) { return kChannels + kDeviceStates * k; }

  // The commanded rotating dipole (field_sources entry with `commanded: true`), or nullptr.
  const field::RotatingDipoleSource* commandedMagnet() const;
  // Its configured pose, zero spin: the magnet input before any command.
  MagnetInput initialMagnetInput() const;
  const device::SupportPlane& floor() const { return floor_; }
  // The lumen the devices move in (plant.yaml `lumen:`), or nullptr.
  const device::Lumen* lumen() const { return lumen_.get(); }
  // The container (plant.yaml `container:`), or nullptr; device k's contact hull.
  const contact::Container* container() const { return container_ ? &*container_ : nullptr; }
  const contact::CapsuleHull& hull(int k) const { return hulls_[k]; }
  // Penetration of a wall or another device is relaxed at this rate [1/s] (contact_solver.h).
  static constexpr double kContactRelaxation = 100.0;

  PlantWorkspace makeWorkspace() const;
  void initialState(double* y) const;                     // zero currents, configured poses
  void absoluteTolerances(double* atol) const;            // per state, from the integration config
  static Quat initialOrientation(const Vec3& axis, double roll);  // x_h -> axis, then roll about x_h

  // dy/dt at (t, y) for the given inputs. No allocation.
  void derivative(double t, const double* y, const PlantInputs& in, PlantWorkspace& ws, double* ydot) const;
  // The devices' part of derivative() with the coil currents given (the closed-form circuit step,
  // PlantSimulator): y_dev, ydot_dev are the full state's device entries (7 per device, without the currents).
  void deviceDerivative(double t, const Vec3& currents, const double* y_dev, const PlantInputs& in,
                        PlantWorkspace& ws, double* ydot_dev) const;
  // Whether derivative() would form a contact (container walls, device pairs) with device k displaced towards it
  // by up to reach[k] [m], at the poses of the workspace's last evaluation: a contact's onset is a jump of the
  // right-hand side, so the device integrator restarts at each step while one is that near (PlantSimulator).
  // `scratch` takes the contacts (reserved by the caller: no allocation).
  bool contactWithin(const PlantWorkspace& ws, const std::vector<double>& reach,
                     std::vector<contact::Contact>& scratch) const;

 private:
  PlantConfig config_;
  std::array<AmplifierChannel, kChannels> amplifiers_;
  std::vector<std::shared_ptr<const device::DeviceModel>> devices_;
  field::FieldSourceSet sources_;  // prototype of the workspace's sources (state at its configured values)
  int coil_source_ = -1;
  int magnet_source_ = -1;
  device::SupportPlane floor_;
  std::shared_ptr<const device::Lumen> lumen_;
  std::optional<contact::Container> container_;
  std::array<contact::WallPlane, 6> walls_{};
  std::vector<contact::CapsuleHull> hulls_;
  std::vector<char> rolls_on_floor_;  // the type's own no-slip floor contact replaces the container's floor wall
  // World twist of device k under world loads (its type's twist law with the floor or lumen as support).
  contact::BodyTwist worldTwist(int k, const Mat3& R, const Vec3& p, const Vec3& force, const Vec3& torque) const;
};

}  // namespace rotamag::plant
