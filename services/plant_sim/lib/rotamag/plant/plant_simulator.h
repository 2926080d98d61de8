#pragma once
// Integrates a PlantModel in fixed output steps. Between steps it holds the inputs: the last coil command per
// channel, extrapolated with its rate for at most 5 ms and then held (a real DAQ holds its last output; zeroing is
// the drive's job), the i^2 t state of each amplifier, and the quaternion renormalisation.
// Each step, by default: the coil circuits in closed form (circuit_step.h) whenever no servo can reach its rail,
// and the device states by SUNDIALS CVODE (BDF, dense) kept running across steps, its right-hand side fed with the
// closed-form currents (a new command jumps i_ref but not i, so nothing restarts it). Otherwise, or always with
// CircuitIntegration::kCvode, CVODE on the full state (currents and devices), restarted at each jump of i_ref.
#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "rotamag/plant/circuit_step.h"
#include "rotamag/plant/plant_model.h"

namespace rotamag::plant {

struct DeviceSnapshot {
  Vec3 position = Vec3::Zero();          // O_h [m]
  Quat orientation = Quat::Identity();   // world_R_helix (unit)
  DeviceOutputs outputs;                 // velocity, angular velocity, magnetic torque/force, field
};

struct SimulatorStats {
  long steps = 0;             // output steps taken
  long cvode_steps = 0;       // internal CVODE steps
  long rhs_evaluations = 0;
  long reinits = 0;           // CVodeReInit calls (command jumps, renormalisations, pose resets)
  long renormalisations = 0;
  long integrator_failures = 0;  // CVODE failed a step: the state went back to the last good one, CVODE restarted
  long closed_form_steps = 0;    // output steps (or pieces) whose coil currents were stepped in closed form
  long integrator_switches = 0;  // restarts of one integrator taking over from the other (not in `reinits`)
};

// How the coil circuits are integrated (docs/plant.md "Integration").
enum class CircuitIntegration {
  kClosedForm,  // closed form when off the rails, CVODE on the device states only (the default)
  kCvode,       // CVODE on the full state at every step (the reference the closed form is tested against)
};

// A CVODE failure the simulator recovered from (docs/plant.md "Integrator failures").
struct IntegratorFailure {
  double time = 0.0;      // model time of the step's end [s]
  int flag = 0;           // CVODE's return flag
  std::string message;    // "CVode failed: CV_CONV_FAILURE (-4) at t = ... s"
};

class PlantSimulator {
 public:
  explicit PlantSimulator(const PlantModel& model,
                          CircuitIntegration circuit = CircuitIntegration::kClosedForm);
  ~PlantSimulator();
  PlantSimulator(const PlantSimulator&) = delete;
  PlantSimulator& operator=(const PlantSimulator&) = delete;

  const PlantModel& model() const { return model_; }

  // New coil command, applying from the current model time. A jump of the reference restarts CVODE.
  void setCommand(const Vec3& current, const Vec3& current_rate, bool enabled);
  // New streamed command (docs/drive.md "Streamed output"): `s` (its own start is ignored) plays from model time
  // `start` (the command's stamp; at most time(); NaN = time()), sample j at start + j s.period; past its end each
  // channel ramps to 0 A over safe_ramp_time (> 0).
  void setCommandSchedule(const drive::OutputSchedule& s, double safe_ramp_time, bool enabled,
                          double start = std::numeric_limits<double>::quiet_NaN());
  bool playingSchedule() const { return inputs_.schedule.active; }

  // New magnet command (only with a commanded rotating_dipole; otherwise ignored), applying from the current model
  // time: pose held, spin angle advancing at spin_rate (MagnetInput). enabled = false holds the magnet where it is
  // now, not spinning. A change of the magnet's state at the present time (not the continuation of the previous
  // command) restarts CVODE.
  void setMagnetCommand(const Vec3& position, const Quat& orientation, double spin_angle, double spin_rate,
                        bool enabled);
  // New streamed magnet command (docs/drive.md "Streamed output"): `s` (its start is ignored; outputs as in
  // MagnetInput::schedule) plays from the current model time; past its end the magnet moves to safe_position at
  // <= safe_speed per axis, orientation held, spinning on at the last rate. enabled = false as setMagnetCommand.
  void setMagnetSchedule(const drive::OutputSchedule& s, const Vec3& safe_position, double safe_speed, bool enabled,
                         double start = std::numeric_limits<double>::quiet_NaN());
  bool hasCommandedMagnet() const { return model_.commandedMagnet() != nullptr; }
  // The commanded magnet at time(): pose, spin angle and rate, staleness (configured pose before any command).
  MagnetSnapshot magnet() const { return magnetAt(inputs_.magnet, t_); }
  // Its dipole moment in the world at time() [A m^2] (zero without a commanded magnet).
  Vec3 magnetMoment() const;
  const MagnetInput& magnetInput() const { return inputs_.magnet; }

  // Advances by one configured step (integration.step), or by dt.
  void step();
  void advance(double dt);

  double time() const { return t_; }
  Vec3 currents() const;                       // coil currents [A]
  Vec3 voltages() const;                       // amplifier outputs at time() [V]
  Vec3 currentReferences() const;              // i_ref after limits at time() [A]
  uint32_t faultFlags() const { return flags_now_; }        // at time()
  uint32_t takeFaultFlags();                   // OR of every step's flags since the last call
  const I2tState& thermal(int channel) const { return thermal_[channel]; }
  Vec3 fieldAtCenter() const;                  // coil model field at the workspace centre [T]

  DeviceSnapshot device(int k) const;
  // | |q| - 1 | of device k's quaternion as integrated (before the output normalisation).
  double quaternionNormError(int k) const;
  // Moves a device (tests, resets); restarts CVODE.
  void setDevicePose(int k, const Vec3& position, const Quat& orientation);

  const SimulatorStats& stats() const;
  // The failures since the last call (at most the last kFailureLog); the count is stats().integrator_failures.
  // A failed step still advances time(): the devices hold the state of the last good step (positions projected
  // into the container), CVODE is restarted from it and the inputs keep applying (docs/plant.md).
  static constexpr std::size_t kFailureLog = 16;
  std::vector<IntegratorFailure> takeIntegratorFailures();
  long integratorFailures() const { return stats_.integrator_failures; }

 private:
  // advance() without the step count: the pieces of one output step cut at an amplifier-watchdog trip.
  void integrate(double dt);
  struct Cvode;  // SUNDIALS objects (kept out of this header)
  friend struct Cvode;

  // Restart the full-state / the device integrator from y at t_; `jump`: because of a jump (counted in reinits),
  // else a switch between the integrators (integrator_switches).
  void reinit(bool jump = true);
  void reinitDevices(bool jump);
  int stepFull(double t_end);                            // CVODE flag
  int stepDevices(const CircuitStep& c, double t_end);  // CVODE flag; y's currents from the closed form
  void recover(int flag, double t_end);  // after a failed CVode call
  void evaluateOutputs();
  void applyMagnetInput(const MagnetSnapshot& before, MagnetInput next);  // restarts CVODE on a jump

  const PlantModel& model_;
  CircuitIntegration circuit_;
  PlantInputs inputs_;
  PlantWorkspace ws_;   // scratch of the RHS (overwritten by CVODE's internal evaluations)
  PlantWorkspace out_;  // outputs at time()
  std::array<I2tState, CoilSystem::kChannels> thermal_{};
  double t_ = 0.0;
  bool need_reinit_ = false;          // full-state integrator: a jump of i_ref or of the state
  bool need_device_reinit_ = false;   // device integrator: a jump of the device states or of the magnet
  bool full_current_ = true;          // the full-state integrator's history ends at (t_, y)
  bool devices_current_ = false;      // the device integrator's history ends at (t_, y's device states)
  const CircuitStep* circuit_step_ = nullptr;  // the step the device RHS reads its currents from
  uint32_t flags_now_ = 0;
  uint32_t flags_accumulated_ = 0;
  std::vector<double> ydot_;  // derivative scratch of evaluateOutputs()
  mutable SimulatorStats stats_;
  long banked_steps_ = 0;
  long banked_rhs_ = 0;
  std::vector<double> last_good_;  // the state after the last successful step (finite)
  std::vector<IntegratorFailure> failures_;
  std::vector<double> reach_;                   // per device: how far it may move in one step [m]
  std::vector<contact::Contact> near_contacts_;  // scratch of PlantModel::contactWithin
  std::unique_ptr<Cvode> cv_;   // full state: y (the state of record)
  std::unique_ptr<Cvode> dev_;  // device states only (its y is scratch, copied into cv_->y after each step)
};

}  // namespace rotamag::plant
