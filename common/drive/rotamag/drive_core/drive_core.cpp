#include "rotamag/drive_core/drive_core.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace rotamag::drive {
namespace {

constexpr std::size_t kMaxQueuedEvents = 256;
constexpr double kMaxTickDt = 0.05;  // [s] a longer stall is stepped as this (bounded jumps after a hiccup)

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

DriveCoreBase::DriveCoreBase(const DriveCoreConfig& config, Allocator& allocator, Port& port)
    : config_(config), allocator_(allocator), port_(port) {
  if (!(std::isfinite(config_.watchdog_timeout) && config_.watchdog_timeout > 0))
    throw std::invalid_argument("drive core: watchdog_timeout must be finite and > 0");
  if (!(std::isfinite(config_.shutdown_ramp_time) && config_.shutdown_ramp_time > 0))
    throw std::invalid_argument("drive core: shutdown_ramp_time must be finite and > 0");
  const int n = allocator_.outputCount();
  if (n < 1 || n > kMaxOutputs)
    throw std::invalid_argument("drive core: the allocator has " + std::to_string(n) + " outputs (1.." +
                                std::to_string(kMaxOutputs) + " supported)");
  for (int i = 0; i < n; ++i) {
    limits_[i] = allocator_.outputLimits(i);
    if (std::isnan(limits_[i].max_abs) || std::isnan(limits_[i].max_abs_rate) || limits_[i].max_abs < 0 ||
        limits_[i].max_abs_rate < 0)
      throw std::invalid_argument("drive core: limits of output " + std::to_string(i) + " must be >= 0");
  }
  frame_.count = n;
  status_.outputs.count = n;
  measures_ = port_.canMeasure();
  if (!(std::isfinite(config_.stream_horizon) && config_.stream_horizon >= 0))
    throw std::invalid_argument("drive core: stream_horizon must be finite and >= 0");
  if (config_.stream_horizon > 0) {
    if (!(std::isfinite(config_.stream_period) && config_.stream_period > 0))
      throw std::invalid_argument("drive core: stream_period must be finite and > 0");
    const long count = std::lround(config_.stream_horizon / config_.stream_period) + 1;
    if (count > kMaxScheduleSamples)
      throw std::invalid_argument("drive core: stream_horizon / stream_period = " + std::to_string(count - 1) +
                                  " samples (at most " + std::to_string(kMaxScheduleSamples - 1) + ")");
    for (int i = 0; i < n; ++i) {
      const SafeMotion& m = config_.safe_outputs.motion[i];
      if (m.kind == SafeMotion::Kind::kRampToZero && !(std::isfinite(m.time) && m.time > 0))
        throw std::invalid_argument("drive core: safe ramp time of output " + std::to_string(i) + " must be > 0");
      if (m.kind == SafeMotion::Kind::kApproach &&
          !(std::isfinite(m.speed) && m.speed > 0 && std::isfinite(m.target)))
        throw std::invalid_argument("drive core: safe approach of output " + std::to_string(i) +
                                    " needs a finite target and a speed > 0");
    }
    stream_count_ = static_cast<int>(count);
    // Both must stream: a port that plays schedules and an allocator that can look ahead.
    streaming_ = port_.acceptsSchedule() && allocator_.lookahead(config_.stream_period, 1, schedules_[0]) > 0;
  }
  status_.streaming = streaming_;
  events_.reserve(kMaxQueuedEvents);
  operator_enabled_ = config_.start_enabled;
  status_.mode = operator_enabled_ ? DriveMode::kIdle : DriveMode::kDisabled;
}

void DriveCoreBase::event(DriveEvent::Kind kind, bool error, std::string message) {
  if (error) status_.last_error = message;
  if (events_.size() >= kMaxQueuedEvents) {
    ++dropped_events_;
    return;
  }
  events_.push_back({kind, error, std::move(message)});
}

void DriveCoreBase::takeEvents(std::vector<DriveEvent>& out) {
  out.clear();
  out.swap(events_);
  events_.reserve(kMaxQueuedEvents);
}

void DriveCoreBase::setMode(DriveMode m, const std::string& why) {
  if (m == status_.mode) return;
  status_.mode = m;
  event(DriveEvent::Kind::kModeChanged, false, std::string("mode ") + modeName(m) + ": " + why);
}

void DriveCoreBase::fault(const std::string& why) {
  // The output can no longer be trusted: drop it at once, latch until re-armed.
  allocator_.halt();
  setMode(DriveMode::kFault, why);
  event(DriveEvent::Kind::kFault, true, "fault: " + why);
}

void DriveCoreBase::writeZero() {
  try {
    port_.zero();
    zero_written_ = true;
    schedule_live_ = false;  // the port is at its zero, not playing a schedule
    status_.outputs.setZero();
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

void DriveCoreBase::readPort(double now) {
  if (!measures_) return;
  try {
    if (!port_.read(reading_)) return;
    const uint32_t newly_out_of_range = reading_.out_of_range & ~status_.measured.out_of_range;
    reading_.valid = true;
    reading_.time = now;
    status_.measured = reading_;
    read_failing_ = false;
    if (newly_out_of_range != 0) {
      for (int i = 0; i < reading_.count && i < kMaxOutputs; ++i) {
        if (newly_out_of_range & (1u << i)) {
          event(DriveEvent::Kind::kMeasurement, true,
                "port " + port_.name() + ": measured " + limits_[i].quantity + " " + std::to_string(i) +
                    " at the end of the input range (" + num(reading_.value[i]) + "; the true value may be beyond)");
        }
      }
    }
  } catch (const std::exception& e) {
    ++status_.read_errors;
    status_.measured.valid = false;
    // Once per run of failures: a dead input must not flood the event queue at the loop rate.
    if (!read_failing_) event(DriveEvent::Kind::kMeasurement, true, "port " + port_.name() + ": read failed: " + e.what());
    read_failing_ = true;
  }
}

SetpointResult DriveCoreBase::reject(const std::string& why) {
  ++status_.rejected_setpoints;
  event(DriveEvent::Kind::kRejected, true, "rejected setpoint: " + why);
  return {false, false, why};
}

bool DriveCoreBase::admit(double now, SetpointResult& not_applied) {
  ++status_.accepted_setpoints;
  have_setpoint_ = true;
  last_valid_setpoint_ = now;  // a valid setpoint is the heartbeat, whatever it asks for
  if (shutdown_) {
    not_applied = {true, false, "shutting down"};
    return false;
  }
  if (status_.mode == DriveMode::kDisabled) {
    not_applied = {true, false, "drive disabled (DriveControl enable re-arms)"};
    return false;
  }
  if (status_.mode == DriveMode::kFault) {
    not_applied = {true, false, "drive faulted (DriveControl enable re-arms)"};
    return false;
  }
  return true;
}

SetpointResult DriveCoreBase::idleBySetpoint() {
  allocator_.clearRequest();
  allocator_.rampToZero(kUnbounded);
  status_.limit_scale = 1;
  setMode(DriveMode::kIdle, "setpoint enable = false");
  return {true, true, {}};
}

SetpointResult DriveCoreBase::rejectAdmitted(const std::string& why) {
  ++status_.rejected_setpoints;
  --status_.accepted_setpoints;
  event(DriveEvent::Kind::kRejected, true, "rejected setpoint: " + why);
  return {false, false, why};
}

SetpointResult DriveCoreBase::running(const Grant& grant) {
  status_.limit_scale = grant.scale;
  if (grant.limiting != status_.limiting) {
    status_.limiting = grant.limiting;
    if (grant.limiting.empty()) {
      event(DriveEvent::Kind::kLimitChanged, false, "setpoints feasible again (limit_scale 1)");
    } else {
      std::string detail = allocator_.grantDetail();
      if (detail.empty()) detail = "setpoint limited by " + grant.limiting + " (limit_scale " + num(grant.scale) + ")";
      event(DriveEvent::Kind::kLimitChanged, false, std::move(detail));
    }
  }
  setMode(DriveMode::kRunning, "valid setpoint");
  return {true, true, {}};
}

ControlResult DriveCoreBase::applyControl(bool enable, const std::string& reason, double /*now*/) {
  const std::string why = reason.empty() ? std::string() : ": " + reason;
  if (!enable) {
    operator_enabled_ = false;
    allocator_.clearRequest();
    allocator_.rampToZero(kUnbounded);
    setMode(DriveMode::kDisabled, "DriveControl disable" + why);
    return {true, {}};
  }
  if (shutdown_) return {false, "drive shutting down"};
  operator_enabled_ = true;
  if (status_.mode == DriveMode::kDisabled || status_.mode == DriveMode::kFault) {
    // Re-armed at zero: the drive runs again only on the next valid setpoint, never on a stale one.
    allocator_.rampToZero(kUnbounded);
    setMode(DriveMode::kIdle, "DriveControl enable" + why);
  }
  return {true, {}};
}

void DriveCoreBase::requestShutdown() {
  if (shutdown_) return;
  shutdown_ = true;
  allocator_.rampToZero(config_.shutdown_ramp_time);
  allocator_.clearRequest();
  if (status_.mode != DriveMode::kFault) setMode(DriveMode::kDisabled, "shutdown");
}

void DriveCoreBase::clampFrame(OutputFrame& f) const {
  for (int i = 0; i < f.count; ++i) {
    const OutputLimits& lim = limits_[i];
    if (std::abs(f.value[i]) > lim.max_abs) {
      f.value[i] = std::copysign(lim.max_abs, f.value[i]);
      f.rate[i] = 0;
    }
    if (std::abs(f.rate[i]) > lim.max_abs_rate) f.rate[i] = std::copysign(lim.max_abs_rate, f.rate[i]);
  }
}

void DriveCoreBase::stepAllocator(double dt) {
  // Streaming, the port played the schedule through the whole gap: the reference must have advanced by exactly
  // that much, in the schedule's own steps, so the next schedule starts where the port is.
  if (streaming_) {
    while (dt > 1.5 * config_.stream_period) {
      allocator_.step(config_.stream_period, frame_);
      dt -= config_.stream_period;
    }
  }
  allocator_.step(dt, frame_);
}

void DriveCoreBase::streamExpired(double now, double gap) {
  // The port went to its safe output behind the allocator's back: resume from what it plays now.
  OutputFrame played;
  playSchedule(schedules_[written_], config_.safe_outputs, now, played);
  allocator_.resumeFrom(played);
  schedule_live_ = false;
  ++status_.stream_expirations;
  event(DriveEvent::Kind::kStreamExpired, true,
        "output stream ran out: no tick for " + num(gap) + " s (horizon " + num(config_.stream_horizon) +
            " s); the output went to its safe state, resuming from it");
}

void DriveCoreBase::tick(double now) {
  double dt = have_tick_ ? now - last_tick_ : 0.0;
  const double gap = std::max(dt, 0.0);
  status_.longest_tick_gap = std::max(status_.longest_tick_gap, gap);
  have_tick_ = true;
  last_tick_ = now;
  // A streamed schedule covers a stall up to its horizon (the reference follows it exactly); frames only: a longer
  // stall is stepped as kMaxTickDt (bounded jumps after a hiccup).
  const bool expired = streaming_ && schedule_live_ && now > schedules_[written_].end();
  dt = std::clamp(dt, 0.0, streaming_ && !expired ? std::max(kMaxTickDt, config_.stream_horizon) : kMaxTickDt);
  ++status_.ticks;

  // Heartbeat watchdog: a planner that stopped talking must not leave the output running.
  if (status_.mode == DriveMode::kRunning && have_setpoint_ && now - last_valid_setpoint_ > config_.watchdog_timeout) {
    allocator_.rampToZero(kUnbounded);
    ++status_.watchdog_trips;
    setMode(DriveMode::kWatchdog, "no valid setpoint for " + num(now - last_valid_setpoint_) + " s");
    event(DriveEvent::Kind::kWatchdog, true,
          "watchdog: no valid setpoint for " + num(config_.watchdog_timeout) + " s, ramping to zero");
  }

  if (status_.mode == DriveMode::kFault) {
    writeZero();
    readPort(now);
    return;
  }

  stepAllocator(dt);
  if (expired) {
    streamExpired(now, gap);
    allocator_.step(0.0, frame_);  // the output now, from the resumed state
  }
  frame_.count = status_.outputs.count;
  if (!frame_.allFinite()) {
    int bad = 0;
    while (bad + 1 < frame_.count && std::isfinite(frame_.value[bad]) && std::isfinite(frame_.rate[bad])) ++bad;
    fault(std::string("non-finite ") + limits_[bad].quantity + " command");
    writeZero();
    readPort(now);
    return;
  }

  // Last line of defence, per output: never past the actuator's rating. The allocator keeps a margin, so this
  // should never act; if it does, it is counted and reported as an error.
  bool clamped = false;
  int clamped_output = 0;
  for (int i = 0; i < frame_.count; ++i) {
    const OutputLimits& lim = limits_[i];
    if (std::abs(frame_.value[i]) > lim.max_abs) {
      frame_.value[i] = std::copysign(lim.max_abs, frame_.value[i]);
      frame_.rate[i] = 0;
      if (!clamped) clamped_output = i;
      clamped = true;
    }
    if (std::abs(frame_.rate[i]) > lim.max_abs_rate) {
      frame_.rate[i] = std::copysign(lim.max_abs_rate, frame_.rate[i]);
      if (!clamped) clamped_output = i;
      clamped = true;
    }
  }
  if (clamped) {
    ++status_.hard_clamps;
    if (!last_tick_clamped_)
      event(DriveEvent::Kind::kHardClamp, true,
            std::string("hard per-channel ") + limits_[clamped_output].quantity +
                " clamp acted (allocation bypassed?)");
  }
  last_tick_clamped_ = clamped;

  const bool hold_zero = (status_.mode == DriveMode::kDisabled || shutdown_) && allocator_.atZero();
  if (hold_zero) {
    // A deactivated drive actively writes zero every tick; it does not merely stop writing.
    writeZero();
    readPort(now);
    return;
  }
  try {
    if (streaming_) {
      // The next horizon of samples from the present state; samples[0] is this tick's (clamped) frame.
      OutputSchedule& next = schedules_[1 - written_];
      allocator_.lookahead(config_.stream_period, stream_count_, next);
      next.start = now;
      next.samples[0] = frame_;
      for (int j = 1; j < next.count; ++j) {
        next.samples[j].count = frame_.count;
        clampFrame(next.samples[j]);
      }
      port_.writeSchedule(next, true);
      written_ = 1 - written_;
      schedule_live_ = true;
    } else {
      port_.write(frame_, true);
    }
    zero_written_ = false;
    status_.outputs = frame_;
    status_.output_enabled = true;
  } catch (const std::exception& e) {
    ++status_.port_errors;
    fault("port " + port_.name() + ": " + e.what());
    writeZero();
  }
  readPort(now);
}

}  // namespace rotamag::drive
