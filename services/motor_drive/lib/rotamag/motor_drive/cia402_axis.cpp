#include "rotamag/motor_drive/cia402_axis.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace rotamag::motor {
namespace {

constexpr double kTwoPi = 6.283185307179586;
constexpr int kMaxFramesPerCycle = 64;  // a babbling node must not hold the loop

constexpr uint8_t kNmtStart = 0x01, kNmtPreOperational = 0x80;
constexpr uint8_t kHeartbeatBootUp = 0x00, kHeartbeatOperational = 0x05;
constexpr uint8_t kSdoAbort = 0x80, kSdoDownloadAck = 0x60;

std::string hex(uint32_t v, int digits) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%0*X", digits, v);
  return buf;
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

bool isFault(Cia402State s) { return s == Cia402State::kFault || s == Cia402State::kFaultReactionActive; }

}  // namespace

Cia402State decodeStatusword(uint16_t sw) {
  // CiA 402 statusword: bit 0 ready to switch on, 1 switched on, 2 operation enabled, 3 fault, 5 quick stop
  // (active low), 6 switch on disabled.
  if ((sw & 0x4F) == 0x00) return Cia402State::kNotReadyToSwitchOn;
  if ((sw & 0x4F) == 0x40) return Cia402State::kSwitchOnDisabled;
  if ((sw & 0x6F) == 0x21) return Cia402State::kReadyToSwitchOn;
  if ((sw & 0x6F) == 0x23) return Cia402State::kSwitchedOn;
  if ((sw & 0x6F) == 0x27) return Cia402State::kOperationEnabled;
  if ((sw & 0x6F) == 0x07) return Cia402State::kQuickStopActive;
  if ((sw & 0x4F) == 0x0F) return Cia402State::kFaultReactionActive;
  if ((sw & 0x4F) == 0x08) return Cia402State::kFault;
  return Cia402State::kUnknown;
}

const char* stateName(Cia402State s) {
  switch (s) {
    case Cia402State::kNotReadyToSwitchOn: return "Not ready to switch on";
    case Cia402State::kSwitchOnDisabled: return "Switch on disabled";
    case Cia402State::kReadyToSwitchOn: return "Ready to switch on";
    case Cia402State::kSwitchedOn: return "Switched on";
    case Cia402State::kOperationEnabled: return "Operation enabled";
    case Cia402State::kQuickStopActive: return "Quick stop active";
    case Cia402State::kFaultReactionActive: return "Fault reaction active";
    case Cia402State::kFault: return "Fault";
    case Cia402State::kUnknown: return "unknown (no statusword)";
  }
  return "unknown";
}

const char* axisStateName(Cia402Axis::AxisState s) {
  switch (s) {
    case Cia402Axis::AxisState::kDisabled: return "disabled";
    case Cia402Axis::AxisState::kReady: return "ready";
    case Cia402Axis::AxisState::kEnabled: return "enabled";
    case Cia402Axis::AxisState::kFault: return "fault";
  }
  return "unknown";
}

std::string cia402ConfigError(const Cia402Config& c) {
  auto finitePositive = [](double v) { return std::isfinite(v) && v > 0; };
  if (c.node_id < 1 || c.node_id > 127) return "node_id: must be in 1..127 (got " + std::to_string(c.node_id) + ")";
  if (c.mode != kModeCyclicSynchronousVelocity && c.mode != kModeProfileVelocity)
    return "mode: must be csv (9) or pv (3) (got " + std::to_string(c.mode) + ")";
  if (!finitePositive(c.counts_per_rev)) return "encoder_counts_per_rev: must be finite and > 0";
  if (!std::isfinite(c.encoder_offset)) return "encoder_offset: must be finite";
  if (!finitePositive(c.velocity_units_per_count)) return "velocity_units_per_count: must be finite and > 0";
  if (!finitePositive(c.following_error_window)) return "following_error_window: must be finite and > 0";
  if (!(std::isfinite(c.following_error_time) && c.following_error_time >= 0))
    return "following_error_time: must be finite and >= 0";
  if (!finitePositive(c.feedback_timeout)) return "feedback_timeout: must be finite and > 0";
  if (!(std::isfinite(c.heartbeat_period) && c.heartbeat_period >= 0 && c.heartbeat_period <= 65.535))
    return "heartbeat_period: must be in [0, 65.535] s (0x1017 is in ms, u16)";
  if (!(std::isfinite(c.heartbeat_timeout) && c.heartbeat_timeout >= 0))
    return "heartbeat_timeout: must be finite and >= 0 (0 = not monitored)";
  if (c.heartbeat_timeout > 0 && c.heartbeat_period > 0 && c.heartbeat_timeout <= c.heartbeat_period)
    return "heartbeat_timeout: must exceed heartbeat_period (got " + num(c.heartbeat_timeout) + " <= " +
           num(c.heartbeat_period) + ")";
  if (c.heartbeat_timeout > 0 && c.heartbeat_period == 0)
    return "heartbeat_timeout: needs heartbeat_period > 0 (the drive would send no heartbeat)";
  if (!finitePositive(c.enable_timeout)) return "enable_timeout: must be finite and > 0";
  if (!finitePositive(c.sdo_timeout)) return "sdo_timeout: must be finite and > 0";
  if (!finitePositive(c.quick_stop_deceleration)) return "quick_stop_deceleration: must be finite and > 0";
  if (!finitePositive(c.profile_acceleration)) return "profile_acceleration: must be finite and > 0";
  const double units_per_rad = c.counts_per_rev / kTwoPi * c.velocity_units_per_count;
  if (std::max(c.quick_stop_deceleration, c.profile_acceleration) * units_per_rad > 4294967295.0)
    return "quick_stop_deceleration: does not fit 0x6085 (u32) at this encoder and velocity scale";
  return {};
}

Cia402Axis::Cia402Axis(const Cia402Config& config, CanTransport& transport) : config_(config), transport_(transport) {
  const std::string why = cia402ConfigError(config_);
  if (!why.empty()) throw std::invalid_argument("canopen." + why);
  buildSdoList();
}

void Cia402Axis::buildSdoList() {
  const uint32_t n = static_cast<uint32_t>(config_.node_id);
  auto add = [&](uint16_t index, uint8_t sub, uint8_t size, uint32_t value) {
    sdo_list_[sdo_count_++] = {index, sub, size, value};
  };
  const double units_per_rad = config_.counts_per_rev / kTwoPi * config_.velocity_units_per_count;
  auto accel = [&](double a) { return static_cast<uint32_t>(std::lround(a * units_per_rad)); };
  if (config_.configure_pdos) {
    // Each PDO: disable (COB-ID bit 31), clear its map, write the entries (index << 16 | sub << 8 | bits),
    // set the count, transmission type 1 (synchronous, every SYNC), enable.
    const uint32_t kInvalid = 0x80000000u;
    add(0x1400, 1, 4, kInvalid | (cob::kRpdo1 + n));
    add(0x1600, 0, 1, 0);
    add(0x1600, 1, 4, 0x60400010);  // controlword
    add(0x1600, 2, 4, 0x60600008);  // modes of operation
    add(0x1600, 3, 4, 0x60FF0020);  // target velocity
    add(0x1600, 0, 1, 3);
    add(0x1400, 2, 1, 1);
    add(0x1400, 1, 4, cob::kRpdo1 + n);
    add(0x1800, 1, 4, kInvalid | (cob::kTpdo1 + n));
    add(0x1A00, 0, 1, 0);
    add(0x1A00, 1, 4, 0x60410010);  // statusword
    add(0x1A00, 2, 4, 0x60610008);  // modes of operation display
    add(0x1A00, 3, 4, 0x60640020);  // position actual value
    add(0x1A00, 0, 1, 3);
    add(0x1800, 2, 1, 1);
    add(0x1800, 1, 4, cob::kTpdo1 + n);
    add(0x1801, 1, 4, kInvalid | (cob::kTpdo2 + n));
    add(0x1A01, 0, 1, 0);
    add(0x1A01, 1, 4, 0x606C0020);  // velocity actual value
    add(0x1A01, 2, 4, 0x603F0010);  // error code
    add(0x1A01, 0, 1, 2);
    add(0x1801, 2, 1, 1);
    add(0x1801, 1, 4, cob::kTpdo2 + n);
  }
  add(0x1017, 0, 2, static_cast<uint32_t>(std::lround(config_.heartbeat_period * 1000)));  // producer [ms]
  add(0x605A, 0, 2, 2);  // quick stop option code 2: slow down on the quick-stop ramp, then Switch on disabled
  add(0x6085, 0, 4, accel(config_.quick_stop_deceleration));
  if (config_.mode == kModeProfileVelocity) {
    add(0x6083, 0, 4, accel(config_.profile_acceleration));
    add(0x6084, 0, 4, accel(config_.profile_acceleration));
  }
}

double Cia402Axis::countsToAngle(double counts) const {
  return (counts - config_.encoder_offset) * kTwoPi / config_.counts_per_rev;
}

double Cia402Axis::angleToCounts(double angle) const {
  return angle * config_.counts_per_rev / kTwoPi + config_.encoder_offset;
}

int32_t Cia402Axis::rateToVelocityUnits(double rate) const {
  const double u = rate * config_.counts_per_rev / kTwoPi * config_.velocity_units_per_count;
  const double lim = static_cast<double>(std::numeric_limits<int32_t>::max());
  return static_cast<int32_t>(std::lround(std::clamp(u, -lim, lim)));
}

double Cia402Axis::measuredAngle() const {
  if (!have_position_) return std::numeric_limits<double>::quiet_NaN();
  return countsToAngle(static_cast<double>(position_));
}

double Cia402Axis::measuredRate() const {
  if (!have_velocity_) return std::numeric_limits<double>::quiet_NaN();
  return velocity_actual_ / config_.velocity_units_per_count * kTwoPi / config_.counts_per_rev;
}

Cia402Axis::AxisState Cia402Axis::state() const {
  if (fault_) return AxisState::kFault;
  if (comm_ != Comm::kOperational) return AxisState::kDisabled;
  switch (drive_state_) {
    case Cia402State::kOperationEnabled:
      return mode_display_ == config_.mode ? AxisState::kEnabled : AxisState::kReady;
    case Cia402State::kReadyToSwitchOn:
    case Cia402State::kSwitchedOn:
      return AxisState::kReady;
    case Cia402State::kFault:
    case Cia402State::kFaultReactionActive:
      return AxisState::kFault;
    default:
      return AxisState::kDisabled;
  }
}

void Cia402Axis::trip(const std::string& why) {
  if (fault_) return;
  fault_ = true;
  fault_reason_ = "node " + std::to_string(config_.node_id) + ": " + why;
  ++faults_;
  tracking_ = false;
  beyond_ = false;
  sdo_waiting_ = false;
  reset_pending_ = false;
  was_enabled_ = false;
}

void Cia402Axis::requestFaultReset() {
  if (!fault_) return;
  fault_ = false;
  fault_reason_.clear();
  reset_pending_ = true;
  reset_step_ = 0;
  comm_ = Comm::kBoot;  // restart from NMT: the fault may have been the node's reset or a lost bus
}

void Cia402Axis::cycle(double now, bool enable, double spin_angle, double spin_rate) {
  if (enable && !enable_wanted_) phase_since_ = now;
  enable_wanted_ = enable;
  try {
    receiveAll(now);
    supervise(now, enable, spin_angle);
    sendCycle(now, enable, spin_rate);
  } catch (const std::exception& e) {
    trip("CAN " + transport_.name() + ": " + e.what());
  }
  sent_angle_ = spin_angle;
}

void Cia402Axis::receiveAll(double now) {
  CanFrame f;
  for (int k = 0; k < kMaxFramesPerCycle && transport_.receive(f, 0.0); ++k) handle(f, now);
}

void Cia402Axis::handle(const CanFrame& f, double now) {
  const uint32_t n = static_cast<uint32_t>(config_.node_id);
  if (f.id == cob::kHeartbeat + n && f.len >= 1) {
    last_heartbeat_ = now;
    heartbeat_seen_ = true;
    const uint8_t s = f.data[0] & 0x7F;
    if (comm_ == Comm::kOperational && s == kHeartbeatBootUp) {
      trip("the node rebooted (boot-up message)");
    } else if (comm_ == Comm::kOperational && s != kHeartbeatOperational) {
      trip("the node left NMT operational (heartbeat state " + hex(s, 2) + ")");
    }
  } else if (f.id == cob::kEmcy + n && f.len >= 3) {
    const uint16_t code = getU16(f, 0);
    if (code != 0) {
      error_code_ = code;
      trip("EMCY error code " + hex(code, 4) + " (error register " + hex(f.data[2], 2) + ")");
    }
  } else if (f.id == cob::kTpdo1 + n && f.len >= 7) {
    const uint16_t sw = getU16(f, 0);
    mode_display_ = f.data[2];
    const int32_t counts = getI32(f, 3);
    if (!have_position_) {
      position_ = counts;
      have_position_ = true;
    } else {
      // Wrap-safe increment of the 32-bit counter.
      position_ += static_cast<int32_t>(static_cast<uint32_t>(counts) - static_cast<uint32_t>(last_counts_));
    }
    last_counts_ = counts;
    drive_state_ = decodeStatusword(sw);
    ++feedback_count_;
    last_feedback_ = now;
    if (comm_ == Comm::kStarting) {
      comm_ = Comm::kOperational;
      phase_since_ = now;
      last_heartbeat_ = now;  // the heartbeat is supervised from here
    }
  } else if (f.id == cob::kTpdo2 + n && f.len >= 6) {
    velocity_actual_ = getI32(f, 0);
    have_velocity_ = true;
    const uint16_t code = getU16(f, 4);
    if (code != 0) error_code_ = code;
  } else if (f.id == cob::kSdoTx + n && f.len == 8 && sdo_waiting_ && sdo_next_ < sdo_count_) {
    const SdoWrite& w = sdo_list_[sdo_next_];
    if (getU16(f, 1) != w.index || f.data[3] != w.sub) return;  // not the answer to ours
    if (f.data[0] == kSdoAbort) {
      trip("SDO download " + hex(w.index, 4) + ":" + hex(w.sub, 2) + " aborted (abort code " +
           hex(static_cast<uint32_t>(getI32(f, 4)), 8) + ")");
    } else if (f.data[0] == kSdoDownloadAck) {
      sdo_waiting_ = false;
      ++sdo_next_;
    }
  }
}

void Cia402Axis::supervise(double now, bool enable, double /*spin_angle*/) {
  if (fault_) return;
  switch (comm_) {
    case Comm::kBoot:
      return;
    case Comm::kConfiguring:
      if (sdo_waiting_ && now - sdo_sent_at_ > config_.sdo_timeout) {
        const SdoWrite& w = sdo_list_[sdo_next_];
        trip("SDO download " + hex(w.index, 4) + ":" + hex(w.sub, 2) + " not answered within " +
             num(config_.sdo_timeout) + " s (is the node on the bus?)");
      }
      return;
    case Comm::kStarting:
      if (now - phase_since_ > config_.enable_timeout)
        trip("no TPDO1 within " + num(config_.enable_timeout) + " s of NMT start");
      return;
    case Comm::kOperational:
      break;
  }
  if (now - last_feedback_ > config_.feedback_timeout) {
    trip("feedback timeout: no TPDO1 for " + num(now - last_feedback_) + " s (limit " +
         num(config_.feedback_timeout) + " s)");
    return;
  }
  if (config_.heartbeat_timeout > 0 && now - last_heartbeat_ > config_.heartbeat_timeout) {
    trip("heartbeat timeout: none for " + num(now - last_heartbeat_) + " s (limit " +
         num(config_.heartbeat_timeout) + " s)");
    return;
  }
  if (isFault(drive_state_)) {
    if (!reset_pending_) {
      trip(std::string("the drive reports ") + stateName(drive_state_) + " (error code " + hex(error_code_, 4) + ")");
      return;
    }
  } else if (reset_pending_) {
    reset_pending_ = false;  // the drive left Fault: the reset is done
  }

  const bool enabled = state() == AxisState::kEnabled;
  if (enable && was_enabled_ && !enabled) {
    // Not asked to: a power stage lost under way (safe torque off, under-voltage) or a mode change. Re-enabling
    // by itself would step the motor to the full commanded rate; it is a fault.
    trip(std::string("the drive left Operation enabled by itself (now ") + stateName(drive_state_) +
         ", mode display " + std::to_string(mode_display_) + ")");
    return;
  }
  was_enabled_ = enable && enabled;
  if (enabled || !enable) phase_since_ = now;
  if (enable && !enabled && now - phase_since_ > config_.enable_timeout) {
    trip(std::string(reset_pending_ ? "fault reset not accepted" : "Operation enabled not reached") + " within " +
         num(config_.enable_timeout) + " s (drive state " + stateName(drive_state_) + ")");
    return;
  }

  // Following error, in velocity mode referenced to where both stood on entering Operation enabled.
  if (!(enabled && enable)) {
    tracking_ = false;
    beyond_ = false;
    following_error_ = 0;
    return;
  }
  if (!tracking_) {
    tracking_ = true;
    cmd_ref_ = sent_angle_;
    meas_ref_ = measuredAngle();
    following_error_ = 0;
    return;
  }
  following_error_ = (sent_angle_ - cmd_ref_) - (measuredAngle() - meas_ref_);
  if (std::abs(following_error_) <= config_.following_error_window) {
    beyond_ = false;
    return;
  }
  if (!beyond_) {
    beyond_ = true;
    beyond_since_ = now;
  }
  if (now - beyond_since_ >= config_.following_error_time) {
    trip("following error " + num(following_error_) + " rad beyond +-" + num(config_.following_error_window) +
         " rad for " + num(now - beyond_since_) + " s");
  }
}

void Cia402Axis::send(const CanFrame& f) { transport_.send(f); }

void Cia402Axis::sendNmt(uint8_t command) {
  CanFrame f;
  f.id = cob::kNmt;
  f.len = 2;
  f.data[0] = command;
  f.data[1] = static_cast<uint8_t>(config_.node_id);
  send(f);
}

void Cia402Axis::sendSdo(const SdoWrite& w) {
  CanFrame f;
  f.id = cob::kSdoRx + static_cast<uint32_t>(config_.node_id);
  f.len = 8;
  // Expedited download, size indicated: 0x2F (1 byte), 0x2B (2), 0x23 (4).
  f.data[0] = w.size == 1 ? 0x2F : w.size == 2 ? 0x2B : 0x23;
  putU16(f, 1, w.index);
  f.data[3] = w.sub;
  putI32(f, 4, static_cast<int32_t>(w.value));
  send(f);
}

void Cia402Axis::sendCycle(double now, bool enable, double spin_rate) {
  if (!fault_) {
    if (comm_ == Comm::kBoot) {
      sendNmt(kNmtPreOperational);
      comm_ = Comm::kConfiguring;
      sdo_next_ = 0;
      sdo_waiting_ = false;
      phase_since_ = now;
    }
    if (comm_ == Comm::kConfiguring) {
      if (sdo_waiting_) return;
      if (sdo_next_ < sdo_count_) {
        sendSdo(sdo_list_[sdo_next_]);
        sdo_waiting_ = true;
        sdo_sent_at_ = now;
        return;
      }
      sendNmt(kNmtStart);
      comm_ = Comm::kStarting;
      phase_since_ = now;
    }
  }
  // PDOs flow only once started; before that (or a fault during configuration) there is nothing to stop.
  if (comm_ != Comm::kStarting && comm_ != Comm::kOperational) return;

  uint16_t control = cw::kQuickStop;  // the safe word: zero velocity, quick stop, power stage towards off
  int32_t velocity = 0;
  if (!fault_ && reset_pending_ && isFault(drive_state_)) {
    control = reset_step_ == 0 ? cw::kDisableVoltage : cw::kFaultReset;  // bit 7 rising edge
    reset_step_ ^= 1;
  } else if (!fault_ && enable && comm_ == Comm::kOperational) {
    switch (drive_state_) {
      case Cia402State::kSwitchOnDisabled: control = cw::kShutdown; break;
      case Cia402State::kReadyToSwitchOn: control = cw::kSwitchOn; break;
      case Cia402State::kSwitchedOn: control = cw::kEnableOperation; break;
      case Cia402State::kOperationEnabled:
        control = cw::kEnableOperation;
        if (mode_display_ == config_.mode) velocity = rateToVelocityUnits(spin_rate);
        break;
      case Cia402State::kQuickStopActive: control = cw::kDisableVoltage; break;
      default: break;  // not ready / fault: wait with the safe word
    }
  }
  CanFrame rpdo;
  rpdo.id = cob::kRpdo1 + static_cast<uint32_t>(config_.node_id);
  rpdo.len = 7;
  putU16(rpdo, 0, control);
  rpdo.data[2] = config_.mode;
  putI32(rpdo, 3, velocity);
  send(rpdo);
  CanFrame sync;
  sync.id = cob::kSync;
  sync.len = 0;
  send(sync);
}

}  // namespace rotamag::motor
