#include "rotamag/plant/plant_simulator.h"

#include <cvode/cvode.h>
#include <cvode/cvode_proj.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace rotamag::plant {
namespace {
// A jump of the current reference larger than this many current tolerances restarts CVODE (BDF history would
// otherwise straddle the discontinuity; measured: restarting is also the faster choice, docs/plant.md).
constexpr double kReinitJump = 1.0;
// A magnet command that moves the present magnet state by more than this restarts CVODE too.
constexpr double kMagnetAngleJump = 1e-9;     // [rad]
constexpr double kMagnetPositionJump = 1e-9;  // [m]
}  // namespace

struct PlantSimulator::Cvode {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  N_Vector atol = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  void* mem = nullptr;

  ~Cvode() {
    if (mem) CVodeFree(&mem);
    if (LS) SUNLinSolFree(LS);
    if (A) SUNMatDestroy(A);
    if (atol) N_VDestroy(atol);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }

  static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
    auto* sim = static_cast<PlantSimulator*>(user);
    double* yd = N_VGetArrayPointer(ydot);
    sim->model_.derivative(t, N_VGetArrayPointer(y), sim->inputs_, sim->ws_, yd);
    // A non-finite derivative is a recoverable error: CVODE retries with a smaller step, and reports a failure
    // (recovered by PlantSimulator::recover) if that does not help.
    for (int i = 0, n = sim->model_.stateSize(); i < n; ++i)
      if (!std::isfinite(yd[i])) return 1;
    return 0;
  }

  // The device states alone, the coil currents from the step's closed form at this very t.
  static int rhsDevices(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
    auto* sim = static_cast<PlantSimulator*>(user);
    double* yd = N_VGetArrayPointer(ydot);
    const Vec3 i = circuitCurrents(*sim->circuit_step_, sim->model_, sim->inputs_, t);
    sim->model_.deviceDerivative(t, i, N_VGetArrayPointer(y), sim->inputs_, sim->ws_, yd);
    for (int k = 0, n = N_VGetLength(ydot); k < n; ++k)
      if (!std::isfinite(yd[k])) return 1;
    return 0;
  }

  // CVODE's projection (CVodeSetProjFn) after each internal step of the device integrator: every quaternion back
  // onto |q| = 1, its error estimate onto the sphere's tangent (q-hat . e removed), so the history stays
  // consistent and nothing restarts (a restart per output step cost 6x; docs/decisions.md).
  static int projectDevices(sunrealtype, N_Vector ycur, N_Vector corr, sunrealtype, N_Vector err, void*) {
    const double* y = N_VGetArrayPointer(ycur);
    double* c = N_VGetArrayPointer(corr);
    double* e = err ? N_VGetArrayPointer(err) : nullptr;
    const int n = N_VGetLength(ycur);
    for (int k = 0; k + PlantModel::kDeviceStates <= n; k += PlantModel::kDeviceStates) {
      for (int j = 0; j < 3; ++j) c[k + j] = 0.0;
      const double* q = y + k + 3;
      const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
      if (!(norm > 0.0) || !std::isfinite(norm)) return 1;  // recoverable: CVODE retries the step
      double along = 0.0;
      for (int j = 0; j < 4; ++j) {
        c[k + 3 + j] = q[j] / norm - q[j];
        if (e) along += e[k + 3 + j] * q[j] / norm;
      }
      if (e)
        for (int j = 0; j < 4; ++j) e[k + 3 + j] -= along * q[j] / norm;
    }
    return 0;
  }

  // BDF, dense; y and atol already sized and filled.
  void create(CVRhsFn f, void* user, double rtol, double max_step) {
    const sunindextype n = N_VGetLength(y);
    mem = CVodeCreate(CV_BDF, ctx);
    if (!mem) throw std::runtime_error("CVodeCreate failed");
    check(CVodeInit(mem, f, 0.0, y), "CVodeInit");
    check(CVodeSetUserData(mem, user), "CVodeSetUserData");
    check(CVodeSVtolerances(mem, rtol, atol), "CVodeSVtolerances");
    A = SUNDenseMatrix(n, n, ctx);
    LS = SUNLinSol_Dense(y, A, ctx);
    if (!A || !LS) throw std::runtime_error("SUNDenseMatrix/SUNLinSol_Dense failed");
    check(CVodeSetLinearSolver(mem, LS, A), "CVodeSetLinearSolver");
    check(CVodeSetMaxNumSteps(mem, 100000), "CVodeSetMaxNumSteps");
    // The step never crosses an output boundary (inputs change there), so a bound keeps the first step sane.
    check(CVodeSetMaxStep(mem, max_step), "CVodeSetMaxStep");
  }

  static void check(int flag, const char* what) {
    if (flag >= 0) return;
    char* name = CVodeGetReturnFlagName(flag);
    std::string msg = std::string("CVODE ") + what + " failed: " + (name ? name : "?") + " (" +
                      std::to_string(flag) + ")";
    std::free(name);
    throw std::runtime_error(msg);
  }
};

PlantSimulator::PlantSimulator(const PlantModel& model, CircuitIntegration circuit)
    : model_(model),
      circuit_(circuit),
      ws_(model.makeWorkspace()),
      out_(model.makeWorkspace()),
      ydot_(static_cast<std::size_t>(model.stateSize()), 0.0),
      cv_(std::make_unique<Cvode>()) {
  const int n = model_.stateSize();
  for (int c = 0; c < CoilSystem::kChannels; ++c) inputs_.current_limit[c] = thermal_[c].limit(model_.amplifier(c));
  inputs_.magnet = model_.initialMagnetInput();
  const IntegrationConfig& ic = model_.config().integration;

  if (SUNContext_Create(nullptr, &cv_->ctx) != 0) throw std::runtime_error("SUNContext_Create failed");
  cv_->y = N_VNew_Serial(n, cv_->ctx);
  cv_->atol = N_VNew_Serial(n, cv_->ctx);
  if (!cv_->y || !cv_->atol) throw std::runtime_error("N_VNew_Serial failed");
  model_.initialState(N_VGetArrayPointer(cv_->y));
  model_.absoluteTolerances(N_VGetArrayPointer(cv_->atol));
  cv_->create(&Cvode::rhs, this, ic.rtol, ic.step);

  const int n_dev = n - CoilSystem::kChannels;
  if (circuit_ == CircuitIntegration::kClosedForm && n_dev > 0) {
    dev_ = std::make_unique<Cvode>();
    if (SUNContext_Create(nullptr, &dev_->ctx) != 0) throw std::runtime_error("SUNContext_Create failed");
    dev_->y = N_VNew_Serial(n_dev, dev_->ctx);
    dev_->atol = N_VNew_Serial(n_dev, dev_->ctx);
    if (!dev_->y || !dev_->atol) throw std::runtime_error("N_VNew_Serial failed");
    std::copy(N_VGetArrayPointer(cv_->y) + CoilSystem::kChannels, N_VGetArrayPointer(cv_->y) + n,
              N_VGetArrayPointer(dev_->y));
    std::copy(N_VGetArrayPointer(cv_->atol) + CoilSystem::kChannels, N_VGetArrayPointer(cv_->atol) + n,
              N_VGetArrayPointer(dev_->atol));
    dev_->create(&Cvode::rhsDevices, this, ic.rtol, ic.step);
    Cvode::check(CVodeSetProjFn(dev_->mem, &Cvode::projectDevices), "CVodeSetProjFn");
    devices_current_ = true;
  }
  last_good_.assign(N_VGetArrayPointer(cv_->y), N_VGetArrayPointer(cv_->y) + n);
  failures_.reserve(kFailureLog);
  reach_.assign(static_cast<std::size_t>(model_.deviceCount()), 0.0);
  const std::size_t nd = static_cast<std::size_t>(model_.deviceCount());
  near_contacts_.reserve(12 * nd + nd * (nd - 1) / 2);
  evaluateOutputs();
}

PlantSimulator::~PlantSimulator() = default;

void PlantSimulator::reinit(bool jump) {
  long v = 0;  // CVodeReInit zeroes CVODE's counters: bank them first
  if (CVodeGetNumSteps(cv_->mem, &v) >= 0) banked_steps_ += v;
  if (CVodeGetNumRhsEvals(cv_->mem, &v) >= 0) banked_rhs_ += v;
  Cvode::check(CVodeReInit(cv_->mem, t_, cv_->y), "CVodeReInit");
  ++(jump ? stats_.reinits : stats_.integrator_switches);
  need_reinit_ = false;
  full_current_ = true;
}

void PlantSimulator::reinitDevices(bool jump) {
  long v = 0;
  if (CVodeGetNumSteps(dev_->mem, &v) >= 0) banked_steps_ += v;
  if (CVodeGetNumRhsEvals(dev_->mem, &v) >= 0) banked_rhs_ += v;
  const double* y = N_VGetArrayPointer(cv_->y);
  std::copy(y + CoilSystem::kChannels, y + model_.stateSize(), N_VGetArrayPointer(dev_->y));
  Cvode::check(CVodeReInit(dev_->mem, t_, dev_->y), "CVodeReInit");
  ++(jump ? stats_.reinits : stats_.integrator_switches);
  need_device_reinit_ = false;
  devices_current_ = true;
}

int PlantSimulator::stepFull(double t_end) {
  // A stale history (the other integrator ran) restarts anyway: a switch, whatever else changed meanwhile.
  if (need_reinit_ || !full_current_) reinit(full_current_);
  Cvode::check(CVodeSetStopTime(cv_->mem, t_end), "CVodeSetStopTime");
  sunrealtype t_ret = t_;
  const int flag = CVode(cv_->mem, t_end, cv_->y, &t_ret, CV_NORMAL);
  devices_current_ = false;  // the device integrator's history ends before this step
  need_device_reinit_ = false;
  return flag;
}

int PlantSimulator::stepDevices(const CircuitStep& c, double t_end) {
  if (need_device_reinit_ || !devices_current_) reinitDevices(devices_current_);
  circuit_step_ = &c;
  Cvode::check(CVodeSetStopTime(dev_->mem, t_end), "CVodeSetStopTime");
  sunrealtype t_ret = t_;
  const int flag = CVode(dev_->mem, t_end, dev_->y, &t_ret, CV_NORMAL);
  circuit_step_ = nullptr;
  double* y = N_VGetArrayPointer(cv_->y);
  const Vec3 i = circuitCurrents(c, model_, inputs_, t_end);
  for (int k = 0; k < CoilSystem::kChannels; ++k) y[k] = i[k];
  const double* yd = N_VGetArrayPointer(dev_->y);
  std::copy(yd, yd + (model_.stateSize() - CoilSystem::kChannels), y + CoilSystem::kChannels);
  full_current_ = false;  // the full-state integrator's history ends before this step
  need_reinit_ = false;
  ++stats_.closed_form_steps;
  return flag;
}

namespace {

// The amplifiers' references at time t under `in`, after the limits (the reference does not depend on the coil
// current: circuit_step.h's servoReferences, with the amplifier watchdog applied).
std::array<double, CoilSystem::kChannels> references(const PlantModel& model, const PlantInputs& in, double t) {
  const auto s = servoReferences(model, in, in.enabled && !model.amplifierWatchdogTripped(in, t), t);
  std::array<double, CoilSystem::kChannels> r{};
  for (int c = 0; c < CoilSystem::kChannels; ++c) r[c] = s[c].i_ref;
  return r;
}

}  // namespace

void PlantSimulator::setCommandSchedule(const drive::OutputSchedule& s, double safe_ramp_time, bool enabled,
                                        double start) {
  const auto before = references(model_, inputs_, t_);
  CoilSchedule& cs = inputs_.schedule;
  cs.schedule.period = s.period;
  cs.schedule.count = s.count;
  cs.schedule.start = std::isnan(start) ? t_ : std::min(start, t_);
  std::copy(s.samples.begin(), s.samples.begin() + s.count, cs.schedule.samples.begin());
  for (auto& m : cs.safe.motion) {
    m.kind = drive::SafeMotion::Kind::kRampToZero;
    m.time = safe_ramp_time;
  }
  cs.active = true;
  inputs_.enabled = enabled;
  const drive::OutputFrame& f = s.samples[0];
  for (int c = 0; c < CoilSystem::kChannels; ++c) inputs_.command[c] = ChannelCommand{f.value[c], f.rate[c], t_};
  const auto after = references(model_, inputs_, t_);
  const double atol_i = model_.config().integration.atol_current;
  for (int c = 0; c < CoilSystem::kChannels; ++c)
    if (std::abs(after[c] - before[c]) > kReinitJump * atol_i) need_reinit_ = true;
}

void PlantSimulator::setCommand(const Vec3& current, const Vec3& current_rate, bool enabled) {
  // Reference just before and just after the change, at the present time.
  const double* y = N_VGetArrayPointer(cv_->y);
  if (inputs_.schedule.active) {
    // From a schedule to a plain command: compare against what the schedule plays now.
    const auto before = references(model_, inputs_, t_);
    inputs_.schedule.active = false;
    inputs_.enabled = enabled;
    for (int c = 0; c < CoilSystem::kChannels; ++c) inputs_.command[c] = ChannelCommand{current[c], current_rate[c], t_};
    const auto after = references(model_, inputs_, t_);
    for (int c = 0; c < CoilSystem::kChannels; ++c)
      if (std::abs(after[c] - before[c]) > kReinitJump * model_.config().integration.atol_current) need_reinit_ = true;
    return;
  }
  // (No copy of inputs_: it holds a whole schedule, and a copy per 1 ms command was 10 % of the plant's time.)
  const double atol_i = model_.config().integration.atol_current;
  const bool was_on = inputs_.enabled && !model_.amplifierWatchdogTripped(inputs_, t_);
  for (int c = 0; c < CoilSystem::kChannels; ++c) {
    const AmplifierChannel& a = model_.amplifier(c);
    const ChannelCommand next{current[c], current_rate[c], t_};
    const double before = servo(a, inputs_.command[c], was_on, inputs_.current_limit[c], t_, y[c]).i_ref;
    const double after = servo(a, next, enabled, inputs_.current_limit[c], t_, y[c]).i_ref;
    if (std::abs(after - before) > kReinitJump * atol_i) need_reinit_ = true;
    inputs_.command[c] = next;
  }
  inputs_.enabled = enabled;
}

void PlantSimulator::setMagnetCommand(const Vec3& position, const Quat& orientation, double spin_angle,
                                      double spin_rate, bool enabled) {
  if (!hasCommandedMagnet()) return;
  const MagnetSnapshot before = magnetAt(inputs_.magnet, t_);
  MagnetInput next;
  next.received = true;
  next.t_sample = t_;
  next.enabled = enabled;
  if (enabled) {
    next.position = position;
    next.orientation = orientation.normalized();
    next.spin_angle = spin_angle;
    next.spin_rate = spin_rate;
  } else {  // motor and arm disabled: the magnet stays where it is, not spinning
    next.position = before.state.position;
    next.orientation = before.state.orientation;
    next.spin_angle = before.state.spin_angle;
    next.spin_rate = 0.0;
  }
  applyMagnetInput(before, std::move(next));
}

void PlantSimulator::setMagnetSchedule(const drive::OutputSchedule& s, const Vec3& safe_position, double safe_speed,
                                       bool enabled, double start) {
  if (!hasCommandedMagnet()) return;
  if (!enabled || s.count < 1) {
    setMagnetCommand(Vec3::Zero(), Quat::Identity(), 0.0, 0.0, false);
    return;
  }
  const MagnetSnapshot before = magnetAt(inputs_.magnet, t_);
  auto sched = std::make_shared<drive::OutputSchedule>();
  sched->start = std::isnan(start) ? t_ : std::min(start, t_);
  sched->period = s.period;
  sched->count = s.count;
  std::copy(s.samples.begin(), s.samples.begin() + s.count, sched->samples.begin());
  const drive::OutputFrame& f = s.samples[0];
  MagnetInput next;
  next.received = true;
  next.t_sample = t_;
  next.enabled = true;
  next.position = Vec3(f.value[0], f.value[1], f.value[2]);
  next.orientation = Quat(f.value[3], f.value[4], f.value[5], f.value[6]).normalized();
  next.spin_angle = f.value[7];
  next.spin_rate = f.rate[7];
  for (int i = 0; i < 3; ++i) {
    next.safe.motion[i].kind = drive::SafeMotion::Kind::kApproach;
    next.safe.motion[i].target = safe_position[i];
    next.safe.motion[i].speed = safe_speed;
  }
  for (int i = 3; i < 7; ++i) next.safe.motion[i].kind = drive::SafeMotion::Kind::kHold;
  next.safe.motion[7].kind = drive::SafeMotion::Kind::kContinueRate;
  next.schedule = std::move(sched);
  applyMagnetInput(before, std::move(next));
}

void PlantSimulator::applyMagnetInput(const MagnetSnapshot& before, MagnetInput next) {
  const MagnetSnapshot after = magnetAt(next, t_);
  // The spin angle may be wrapped by the drive: only its value modulo 2 pi matters to the field.
  if (std::abs(std::remainder(after.state.spin_angle - before.state.spin_angle, 2.0 * kPi)) > kMagnetAngleJump ||
      (after.state.position - before.state.position).norm() > kMagnetPositionJump ||
      after.state.orientation.angularDistance(before.state.orientation) > kMagnetAngleJump) {
    need_reinit_ = true;
    need_device_reinit_ = true;
  }
  inputs_.magnet = std::move(next);
}

Vec3 PlantSimulator::magnetMoment() const {
  const field::RotatingDipoleSource* src = model_.commandedMagnet();
  if (!src) return Vec3::Zero();
  field::RotatingDipoleSource m(*src);
  m.setState(magnet().state);
  return m.moment();
}

void PlantSimulator::step() { advance(model_.config().integration.step); }

void PlantSimulator::advance(double dt) {
  if (!(dt > 0.0)) return;
  integrate(dt);
  ++stats_.steps;  // one output step, however many pieces integrate() cut it into
}

void PlantSimulator::integrate(double dt) {
  // The amplifiers' watchdog trips inside this step: integrate up to it, restart CVODE on the jump of i_ref.
  const double trip = model_.amplifierWatchdogTrip(inputs_);
  if (trip > t_ + 1e-9 && trip < t_ + dt - 1e-9) {
    const double t_end = t_ + dt;
    integrate(trip - t_);
    need_reinit_ = true;
    integrate(t_end - t_);
    return;
  }
  double* y = N_VGetArrayPointer(cv_->y);
  const double t_end = t_ + dt;
  const int n_state = model_.stateSize();
  bool finite = true;  // a state set from outside (setDevicePose) may be bad: never keep it as the good one
  for (int i = 0; i < n_state && finite; ++i) finite = std::isfinite(y[i]);
  if (finite) std::copy(y, y + n_state, last_good_.begin());
  const Vec3 i_start(last_good_[0], last_good_[1], last_good_[2]);
  std::optional<CircuitStep> closed;
  if (dev_ && finite) closed = closedFormCircuitStep(model_, inputs_, t_, t_end, i_start);
  const int flag = !finite ? CV_ILL_INPUT : closed ? stepDevices(*closed, t_end) : stepFull(t_end);
  y = N_VGetArrayPointer(cv_->y);
  bool ok = flag >= 0;
  for (int i = 0; i < n_state && ok; ++i) ok = std::isfinite(y[i]);
  if (!ok) {
    recover(flag >= 0 ? CV_RHSFUNC_FAIL : flag, t_end);
    y = N_VGetArrayPointer(cv_->y);
  }
  t_ = t_end;

  // i^2 t thermal model of each amplifier (a slow state, updated per step); the limit holds for the next step.
  for (int c = 0; c < CoilSystem::kChannels; ++c) {
    const bool was_folded = thermal_[c].folded;
    thermal_[c].update(model_.amplifier(c), i_start[c], y[c], dt);
    inputs_.current_limit[c] = thermal_[c].limit(model_.amplifier(c));
    if (thermal_[c].folded != was_folded) need_reinit_ = true;  // the clamp moved: a jump of i_ref (not of i)
  }

  // Keep each quaternion unit. CVODE keeps its own history, so a changed state needs a restart.
  const double q_tol = 0.1 * model_.config().integration.atol_quaternion;
  for (int k = 0; k < model_.deviceCount(); ++k) {
    double* q = y + PlantModel::deviceOffset(k) + 3;
    const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (std::abs(n - 1.0) > q_tol) {
      for (int j = 0; j < 4; ++j) q[j] /= n;
      ++stats_.renormalisations;
      need_reinit_ = true;
      need_device_reinit_ = true;
    }
  }
  evaluateOutputs();
  flags_accumulated_ |= flags_now_;
  if (ok) std::copy(y, y + n_state, last_good_.begin());
  // A contact about to start is a jump of the devices' right-hand side that a running BDF history would step over
  // (measured: 24 um of overlap between two rolling devices closing at 50 mm/s): while any device is within twice
  // the distance it moves in a step of a wall or another device, the device integrator restarts at each step
  // (small first steps, as the full-state path at each command; counted in reinits).
  if (dev_) {
    for (int k = 0; k < model_.deviceCount(); ++k) reach_[k] = 2.0 * out_.devices[k].velocity.norm() * dt;
    if (model_.contactWithin(out_, reach_, near_contacts_)) need_device_reinit_ = true;
  }
}

void PlantSimulator::recover(int flag, double t_end) {
  ++stats_.integrator_failures;
  char* name = CVodeGetReturnFlagName(flag);
  IntegratorFailure f;
  f.time = t_end;
  f.flag = flag;
  f.message = std::string("CVode failed: ") + (name ? name : "?") + " (" + std::to_string(flag) + ") in the step to t = " +
              std::to_string(t_end) + " s; state reset to the last good step, integrator restarted";
  std::free(name);
  if (failures_.size() >= kFailureLog) failures_.erase(failures_.begin());
  failures_.push_back(std::move(f));
  // Back to the last good state, each device inside the container (a pose outside it cannot be integrated back).
  double* y = N_VGetArrayPointer(cv_->y);
  std::copy(last_good_.begin(), last_good_.end(), y);
  if (const contact::Container* box = model_.container())
    for (int k = 0; k < model_.deviceCount(); ++k) {
      double* s = y + PlantModel::deviceOffset(k);
      for (int a = 0; a < 3; ++a) s[a] = std::clamp(s[a], box->min[a], box->max[a]);
    }
  t_ = t_end;
  need_reinit_ = true;  // both integrators restart from it
  need_device_reinit_ = true;
}

std::vector<IntegratorFailure> PlantSimulator::takeIntegratorFailures() {
  std::vector<IntegratorFailure> out;
  out.swap(failures_);
  failures_.reserve(kFailureLog);
  return out;
}

void PlantSimulator::evaluateOutputs() {
  model_.derivative(t_, N_VGetArrayPointer(cv_->y), inputs_, out_, ydot_.data());
  flags_now_ = 0;
  for (int c = 0; c < CoilSystem::kChannels; ++c) {
    flags_now_ |= out_.servo[c].flags;
    if (thermal_[c].folded) flags_now_ |= kFaultPeakTrip;
  }
  if (inputs_.enabled && model_.amplifierWatchdogTripped(inputs_, t_)) {
    flags_now_ |= kFaultAmplifierWatchdog;  // outputs at 0 A until a command arrives
  } else if (inputs_.schedule.active && inputs_.enabled) {
    std::array<ChannelCommand, CoilSystem::kChannels> played;
    if (playCoilSchedule(inputs_.schedule, t_, played) != drive::PlaybackPhase::kPlaying)
      flags_now_ |= kFaultCommandExpired;  // the drive's stream ran out: ramping to / at 0 A
  }
}

uint32_t PlantSimulator::takeFaultFlags() {
  const uint32_t f = flags_accumulated_ | flags_now_;
  flags_accumulated_ = 0;
  return f;
}

Vec3 PlantSimulator::currents() const {
  const double* y = N_VGetArrayPointer(cv_->y);
  return Vec3(y[0], y[1], y[2]);
}

Vec3 PlantSimulator::voltages() const {
  return Vec3(out_.servo[0].voltage, out_.servo[1].voltage, out_.servo[2].voltage);
}

Vec3 PlantSimulator::currentReferences() const {
  return Vec3(out_.servo[0].i_ref, out_.servo[1].i_ref, out_.servo[2].i_ref);
}

Vec3 PlantSimulator::fieldAtCenter() const { return model_.coils().field(currents(), Vec3::Zero()).b; }

DeviceSnapshot PlantSimulator::device(int k) const {
  const double* s = N_VGetArrayPointer(cv_->y) + PlantModel::deviceOffset(k);
  DeviceSnapshot d;
  d.position = Vec3(s[0], s[1], s[2]);
  d.orientation = Quat(s[3], s[4], s[5], s[6]).normalized();
  d.outputs = out_.devices[k];
  return d;
}

double PlantSimulator::quaternionNormError(int k) const {
  const double* q = N_VGetArrayPointer(cv_->y) + PlantModel::deviceOffset(k) + 3;
  return std::abs(std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]) - 1.0);
}

void PlantSimulator::setDevicePose(int k, const Vec3& position, const Quat& orientation) {
  double* s = N_VGetArrayPointer(cv_->y) + PlantModel::deviceOffset(k);
  const Quat q = orientation.normalized();
  s[0] = position.x();
  s[1] = position.y();
  s[2] = position.z();
  s[3] = q.w();
  s[4] = q.x();
  s[5] = q.y();
  s[6] = q.z();
  need_reinit_ = true;
  need_device_reinit_ = true;
  evaluateOutputs();
}

const SimulatorStats& PlantSimulator::stats() const {
  long v = 0;
  stats_.cvode_steps = banked_steps_;
  stats_.rhs_evaluations = banked_rhs_;
  for (const Cvode* c : {cv_.get(), dev_.get()}) {  // both integrators
    if (!c) continue;
    if (CVodeGetNumSteps(c->mem, &v) >= 0) stats_.cvode_steps += v;
    if (CVodeGetNumRhsEvals(c->mem, &v) >= 0) stats_.rhs_evaluations += v;
  }
  return stats_;
}

}  // namespace rotamag::plant
