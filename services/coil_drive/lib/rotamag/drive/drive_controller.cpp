#include "rotamag/drive/drive_controller.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace rotamag::drive {
namespace {

constexpr std::size_t kMaxQueuedEvents = 256;
constexpr double kMaxTickDt = 0.05;  // [s] a longer stall is synthesised as this (bounded jumps after a hiccup)

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace

const char* modeName(DriveMode m) {
  switch (m) {
    case DriveMode::kDisabled: return "disabled";
    case DriveMode::kIdle: return "idle";
    case DriveMode::kRunning: return "running";
    case DriveMode::kWatchdog: return "watchdog";
    case DriveMode::kFault: return "fault";
  }
  return "unknown";
}

FieldAllocator makeDriveAllocator(const CoilConfig& coils, const DriveConfig& drive) {
  return FieldAllocator(coils.field_per_amp, coils.channelLimits(), drive.allocation_margin);
}

DriveController::DriveController(const DriveConfig& config, const FieldAllocator& allocator, CoilPort& port)
    : config_(config),
      allocator_(allocator),
      port_(port),
      amp_per_field_(allocator.fieldPerAmp().inverse()),
      setpoint_limits_(config.setpointLimits()),
      synth_(config.synthesisLimits()) {
  validate(config_);
  events_.reserve(kMaxQueuedEvents);
  operator_enabled_ = config_.start_enabled;
  status_.mode = operator_enabled_ ? DriveMode::kIdle : DriveMode::kDisabled;
  updateStatus();
}

void DriveController::event(DriveEvent::Kind kind, bool error, std::string message) {
  if (error) status_.last_error = message;
  if (events_.size() >= kMaxQueuedEvents) {
    ++dropped_events_;
    return;
  }
  events_.push_back({kind, error, std::move(message)});
}

void DriveController::takeEvents(std::vector<DriveEvent>& out) {
  out.clear();
  out.swap(events_);
  events_.reserve(kMaxQueuedEvents);
}

void DriveController::setMode(DriveMode m, const std::string& why) {
  if (m == status_.mode) return;
  status_.mode = m;
  event(DriveEvent::Kind::kModeChanged, false, std::string("mode ") + modeName(m) + ": " + why);
}

void DriveController::fault(const std::string& why) {
  // The output can no longer be trusted: drop the field at once, latch until re-armed.
  synth_.reset(synth_.axis(), synth_.direction());
  status_.requested_magnitude = 0;
  setMode(DriveMode::kFault, why);
  event(DriveEvent::Kind::kFault, true, "fault: " + why);
}

void DriveController::writeZero() {
  try {
    port_.zero();
    zero_written_ = true;
    status_.currents.setZero();
    status_.current_rates.setZero();
    status_.output_enabled = false;
  } catch (const std::exception& e) {
    ++status_.port_errors;
    zero_written_ = false;
    const std::string msg = "port " + port_.name() + ": zero() failed: " + e.what();
    if (status_.mode != DriveMode::kFault) {
      fault(msg);
    } else {
      event(DriveEvent::Kind::kPortError, true, msg);
    }
  }
}

SetpointResult DriveController::applySetpoint(const FieldSetpoint& sp, double now) {
  const std::string why = validateSetpoint(sp, setpoint_limits_);
  if (!why.empty()) {
    ++status_.rejected_setpoints;
    event(DriveEvent::Kind::kRejected, true, "rejected setpoint: " + why);
    return {false, false, why};
  }
  ++status_.accepted_setpoints;
  have_setpoint_ = true;
  last_valid_setpoint_ = now;  // a valid setpoint is the heartbeat, whatever it asks for
  if (shutdown_) return {true, false, "shutting down"};
  if (status_.mode == DriveMode::kDisabled) return {true, false, "drive disabled (DriveControl enable re-arms)"};
  if (status_.mode == DriveMode::kFault) return {true, false, "drive faulted (DriveControl enable re-arms)"};

  const Vec3 axis = sp.axis.normalized();
  if (!sp.enable) {
    synth_.rampToZero(config_.ramp_down_rate);
    status_.requested_magnitude = 0;
    status_.limit_scale = 1;
    setMode(DriveMode::kIdle, "setpoint enable = false");
    return {true, true, {}};
  }

  RotatingAllocation grant;
  try {
    grant = allocateRotating(allocator_, axis, std::abs(sp.angular_velocity), sp.magnitude);  // voltage needs |Omega|
  } catch (const std::exception& e) {
    ++status_.rejected_setpoints;
    --status_.accepted_setpoints;
    event(DriveEvent::Kind::kRejected, true, std::string("rejected setpoint: ") + e.what());
    return {false, false, e.what()};
  }
  // The allocator scales an infeasible magnitude down as a whole: axis and phase are kept (seed ch.2 sec.4.1).
  synth_.setTarget(axis, sp.angular_velocity, grant.magnitude);
  if (sp.phase_reference.cwiseAbs().maxCoeff() > 0) synth_.setPhaseReference(sp.phase_reference);
  status_.requested_magnitude = sp.magnitude;
  status_.limit_scale = grant.scale;
  if (grant.limiting != status_.limiting) {
    status_.limiting = grant.limiting;
    if (grant.feasible) {
      event(DriveEvent::Kind::kLimitChanged, false, "setpoints feasible again (limit_scale 1)");
    } else {
      event(DriveEvent::Kind::kLimitChanged, false,
            "setpoint limited by " + grant.limiting + ": " + num(sp.magnitude) + " T at " +
                num(sp.angular_velocity) + " rad/s granted " + num(grant.magnitude) + " T (limit_scale " +
                num(grant.scale) + ", axis kept)");
    }
  }
  setMode(DriveMode::kRunning, "valid setpoint");
  return {true, true, {}};
}

void DriveController::applyControl(bool enable, const std::string& reason, double /*now*/) {
  if (!enable) {
    operator_enabled_ = false;
    synth_.rampToZero(config_.ramp_down_rate);
    status_.requested_magnitude = 0;
    setMode(DriveMode::kDisabled, "DriveControl disable" + (reason.empty() ? std::string() : ": " + reason));
    return;
  }
  if (shutdown_) return;
  operator_enabled_ = true;
  if (status_.mode == DriveMode::kDisabled || status_.mode == DriveMode::kFault) {
    // Re-armed at zero: the drive runs again only on the next valid setpoint, never on a stale one.
    synth_.rampToZero(config_.ramp_down_rate);
    setMode(DriveMode::kIdle, "DriveControl enable" + (reason.empty() ? std::string() : ": " + reason));
  }
}

void DriveController::requestShutdown() {
  if (shutdown_) return;
  shutdown_ = true;
  // Fast enough to finish within shutdown_ramp_time whatever the present magnitude.
  const double rate = std::max(config_.ramp_down_rate, synth_.magnitude() / config_.shutdown_ramp_time);
  synth_.rampToZero(rate);
  status_.requested_magnitude = 0;
  if (status_.mode != DriveMode::kFault) setMode(DriveMode::kDisabled, "shutdown");
}

void DriveController::tick(double now) {
  double dt = have_tick_ ? now - last_tick_ : 0.0;
  have_tick_ = true;
  last_tick_ = now;
  dt = std::clamp(dt, 0.0, kMaxTickDt);
  ++status_.ticks;

  // Heartbeat watchdog: a planner that stopped talking must not leave the field running.
  if (status_.mode == DriveMode::kRunning && have_setpoint_ && now - last_valid_setpoint_ > config_.watchdog_timeout) {
    synth_.rampToZero(config_.ramp_down_rate);
    ++status_.watchdog_trips;
    setMode(DriveMode::kWatchdog, "no valid setpoint for " + num(now - last_valid_setpoint_) + " s");
    event(DriveEvent::Kind::kWatchdog, true,
          "watchdog: no valid setpoint for " + num(config_.watchdog_timeout) + " s, ramping to zero");
  }

  if (status_.mode == DriveMode::kFault) {
    writeZero();
    updateStatus();
    return;
  }

  if (dt > 0) synth_.step(dt);

  // Feasibility at the present axis and rotation speed: an axis turn may pass through axes that allow less
  // than either end, and phase slews / turns rotate e faster than Omega (voltage V = R i + L di/dt).
  if (!synth_.isZero()) {
    const double cap = allocator_.maxRotatingMagnitude(synth_.axis(), synth_.rotationRateBound());
    if (synth_.limitMagnitude(cap)) ++status_.feasibility_caps;
  }

  // Currents i = K^-1 B and rates di/dt = K^-1 dB/dt (B = K i at the workspace centre, seed ch.2 sec.4.1).
  Vec3 i = amp_per_field_ * synth_.field();
  Vec3 di = amp_per_field_ * synth_.fieldRate();
  if (!i.allFinite() || !di.allFinite()) {
    fault("non-finite current command");
    writeZero();
    updateStatus();
    return;
  }

  // Last line of defence, per channel: never past the amplifier's continuous rating. The allocation above
  // keeps a margin, so this should never act; if it does, it is counted and reported as an error.
  bool clamped = false;
  for (int c = 0; c < 3; ++c) {
    const double lim = allocator_.limits()[c].max_current;
    if (std::abs(i[c]) > lim) {
      i[c] = std::copysign(lim, i[c]);
      di[c] = 0;
      clamped = true;
    }
  }
  if (clamped) {
    ++status_.hard_clamps;
    if (!last_tick_clamped_)
      event(DriveEvent::Kind::kHardClamp, true, "hard per-channel current clamp acted (allocation bypassed?)");
  }
  last_tick_clamped_ = clamped;

  const bool hold_zero = (status_.mode == DriveMode::kDisabled || shutdown_) && synth_.isZero();
  if (hold_zero) {
    // A deactivated drive actively writes zero every tick; it does not merely stop writing.
    writeZero();
    updateStatus();
    return;
  }
  try {
    port_.write(i, di, true);
    zero_written_ = false;
    status_.currents = i;
    status_.current_rates = di;
    status_.output_enabled = true;
  } catch (const std::exception& e) {
    ++status_.port_errors;
    fault("port " + port_.name() + ": " + e.what());
    writeZero();
  }
  updateStatus();
}

void DriveController::updateStatus() {
  status_.axis = synth_.axis();
  status_.angular_velocity = synth_.omega();
  status_.magnitude = synth_.magnitude();
  status_.phase = synth_.phase();
}

}  // namespace rotamag::drive
