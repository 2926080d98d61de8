#pragma once
// A scripted CiA 402 servo drive behind the CanTransport interface (tests of the canopen port without a CAN
// device): NMT (pre-operational / operational), an SDO server for expedited downloads, the CiA 402 power state
// machine on the controlword (applied at SYNC, as a synchronous RPDO), a motor that follows the target velocity
// (integrated into the 32-bit position actual value), TPDO1/TPDO2 on every SYNC, heartbeat, EMCY. Faults and
// failures are injected by the test. Frames sent by the master are recorded.
#include <cmath>
#include <cstdint>
#include <deque>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "rotamag/motor_drive/can_transport.h"
#include "rotamag/motor_drive/cia402_axis.h"

namespace rotamag::motor::test {

struct ManualClock {
  double t = 0;
};

class FakeCia402Drive : public CanTransport {
 public:
  struct Rpdo {
    double time;
    uint16_t controlword;
    uint8_t mode;
    int32_t target_velocity;
  };

  FakeCia402Drive(int node_id, ManualClock& clock, double heartbeat_period = 0.1)
      : node_(static_cast<uint32_t>(node_id)), clock_(clock), hb_period_(heartbeat_period) {}

  // --- CanTransport (the master's side of the bus)
  void send(const CanFrame& f) override {
    if (send_fails_) throw std::runtime_error("write: No buffer space available");
    sent_.push_back(f);
    if (f.id == cob::kNmt && f.len == 2 && (f.data[1] == node_ || f.data[1] == 0)) {
      nmt_log_.push_back(f.data[0]);
      if (f.data[0] == 0x01) nmt_ = 0x05;
      if (f.data[0] == 0x80) nmt_ = 0x7F;
      if (f.data[0] == 0x02) nmt_ = 0x04;
    } else if (f.id == cob::kSdoRx + node_ && f.len == 8) {
      sdo(f);
    } else if (f.id == cob::kRpdo1 + node_ && nmt_ == 0x05 && f.len == 7) {
      rpdo_ = {clock_.t, getU16(f, 0), f.data[2], getI32(f, 3)};
      rpdos_.push_back(rpdo_);
    } else if (f.id == cob::kSync && nmt_ == 0x05) {
      sync();
    }
  }
  bool receive(CanFrame& f, double /*timeout*/) override {
    heartbeat();
    if (rx_.empty()) return false;
    f = rx_.front();
    rx_.pop_front();
    return true;
  }
  std::string name() const override { return "fake"; }

  // --- injections
  void injectFault(uint16_t error_code) {  // a drive fault: EMCY, then statusword Fault
    error_code_ = error_code;
    state_ = Cia402State::kFault;
    velocity_ = 0;
    CanFrame e;
    e.id = cob::kEmcy + node_;
    e.len = 8;
    putU16(e, 0, error_code);
    e.data[2] = 0x01;  // error register: generic
    rx_.push_back(e);
  }
  void faultWithoutEmcy(uint16_t error_code) {  // statusword Fault only (an EMCY lost on the bus)
    error_code_ = error_code;
    state_ = Cia402State::kFault;
    velocity_ = 0;
  }
  void reboot() {  // a node reset: boot-up message, pre-operational, power stage off
    nmt_ = 0x7F;
    state_ = Cia402State::kSwitchOnDisabled;
    velocity_ = 0;
    CanFrame b;
    b.id = cob::kHeartbeat + node_;
    b.len = 1;
    b.data[0] = 0x00;
    rx_.push_back(b);
  }
  void dropPowerStage() {  // e.g. safe torque off: Switch on disabled without a fault
    state_ = Cia402State::kSwitchOnDisabled;
    velocity_ = 0;
  }
  void setStalled(bool s) { stalled_ = s; }            // the rotor does not turn (jammed, no torque)
  void setMuteTpdo(bool m) { mute_tpdo_ = m; }         // no feedback (cable, node hung)
  void setMuteHeartbeat(bool m) { mute_hb_ = m; }
  void setSdoSilent(bool s) { sdo_silent_ = s; }       // SDO requests go unanswered
  void abortSdo(uint16_t index, uint8_t sub) { abort_ = {index, sub}; }
  void setRefuseReset(bool r) { refuse_reset_ = r; }   // the fault cause persists
  void setSendFails(bool f) { send_fails_ = f; }
  void setPosition(int64_t counts) {
    position_ = counts;
    pos_ = static_cast<double>(counts);
  }
  void clearError() { error_code_ = 0; }

  // --- inspection
  Cia402State state() const { return state_; }
  uint8_t nmtState() const { return nmt_; }
  int64_t position() const { return position_; }
  double velocity() const { return velocity_; }
  const std::vector<Rpdo>& rpdos() const { return rpdos_; }
  const std::vector<CanFrame>& sent() const { return sent_; }
  const std::vector<uint8_t>& nmtLog() const { return nmt_log_; }
  const std::vector<Cia402State>& stateLog() const { return state_log_; }
  // SDO object written (index, sub) -> value; false if never written.
  bool object(uint16_t index, uint8_t sub, uint32_t& value) const {
    const auto it = objects_.find({index, sub});
    if (it == objects_.end()) return false;
    value = it->second;
    return true;
  }
  int sdoWrites() const { return sdo_writes_; }
  void clearLogs() {
    rpdos_.clear();
    sent_.clear();
    nmt_log_.clear();
    state_log_.clear();
  }

  static uint16_t statusword(Cia402State s) {
    // bit 4 voltage enabled, bit 9 remote: set as a real drive does, so the master must mask them away
    switch (s) {
      case Cia402State::kNotReadyToSwitchOn: return 0x0200;
      case Cia402State::kSwitchOnDisabled: return 0x0250;
      case Cia402State::kReadyToSwitchOn: return 0x0231;
      case Cia402State::kSwitchedOn: return 0x0233;
      case Cia402State::kOperationEnabled: return 0x0237;
      case Cia402State::kQuickStopActive: return 0x0217;
      case Cia402State::kFaultReactionActive: return 0x021F;
      case Cia402State::kFault: return 0x0218;
      default: return 0;
    }
  }

  double quick_stop_deceleration = 1000 * 16384 / (2 * 3.141592653589793);  // [counts/s^2]

 private:
  void setState(Cia402State s) {
    if (s == state_) return;
    state_ = s;
    state_log_.push_back(s);
  }
  void sdo(const CanFrame& f) {
    if (sdo_silent_) return;
    const uint16_t index = getU16(f, 1);
    const uint8_t sub = f.data[3];
    CanFrame r;
    r.id = cob::kSdoTx + node_;
    r.len = 8;
    putU16(r, 1, index);
    r.data[3] = sub;
    if (abort_.first == index && abort_.second == sub) {
      r.data[0] = 0x80;
      putI32(r, 4, 0x06090011);  // sub-index does not exist
    } else if (f.data[0] == 0x2F || f.data[0] == 0x2B || f.data[0] == 0x23) {
      const uint32_t v = static_cast<uint32_t>(getI32(f, 4));
      const uint32_t mask = f.data[0] == 0x2F ? 0xFFu : f.data[0] == 0x2B ? 0xFFFFu : 0xFFFFFFFFu;
      objects_[{index, sub}] = v & mask;
      ++sdo_writes_;
      if (index == 0x1017) hb_period_ = (v & mask) * 1e-3;
      r.data[0] = 0x60;
    } else {
      r.data[0] = 0x80;
      putI32(r, 4, 0x05040001);  // command specifier not valid
    }
    rx_.push_back(r);
  }
  void sync() {
    const double dt = have_sync_ ? clock_.t - last_sync_ : 0.0;
    have_sync_ = true;
    last_sync_ = clock_.t;
    // The past period at the velocity taken at the last SYNC; then the state machine on the latest
    // controlword, and the velocity for the coming period (a synchronous RPDO acts at SYNC).
    pos_ += velocity_ * dt;
    position_ = static_cast<int64_t>(std::llround(pos_));
    transition(rpdo_.controlword);
    if (state_ == Cia402State::kOperationEnabled) {
      velocity_ = stalled_ ? 0.0 : rpdo_.target_velocity;
    } else if (state_ == Cia402State::kQuickStopActive) {
      const double dv = quick_stop_deceleration * dt;
      velocity_ = std::abs(velocity_) <= dv ? 0.0 : velocity_ - std::copysign(dv, velocity_);
      if (velocity_ == 0) setState(Cia402State::kSwitchOnDisabled);  // quick stop option code 2
    } else {
      velocity_ = 0;
    }
    last_cw_ = rpdo_.controlword;
    mode_display_ = rpdo_.mode;
    if (mute_tpdo_) return;
    CanFrame t1;
    t1.id = cob::kTpdo1 + node_;
    t1.len = 7;
    putU16(t1, 0, statusword(state_));
    t1.data[2] = mode_display_;
    putI32(t1, 3, static_cast<int32_t>(static_cast<uint32_t>(static_cast<uint64_t>(position_))));  // 32-bit wrap
    rx_.push_back(t1);
    CanFrame t2;
    t2.id = cob::kTpdo2 + node_;
    t2.len = 6;
    putI32(t2, 0, static_cast<int32_t>(std::lround(velocity_)));
    putU16(t2, 4, error_code_);
    rx_.push_back(t2);
  }
  // CiA 402 transitions (the numbers of the standard's state diagram in comments).
  void transition(uint16_t c) {
    const bool shutdown = (c & 0x87) == 0x06, switch_on = (c & 0x8F) == 0x07, enable_op = (c & 0x8F) == 0x0F;
    const bool disable_voltage = (c & 0x82) == 0x00, quick_stop = (c & 0x86) == 0x02;
    switch (state_) {
      case Cia402State::kNotReadyToSwitchOn: setState(Cia402State::kSwitchOnDisabled); break;  // 1
      case Cia402State::kSwitchOnDisabled:
        if (shutdown) setState(Cia402State::kReadyToSwitchOn);  // 2
        break;
      case Cia402State::kReadyToSwitchOn:
        if (switch_on) setState(Cia402State::kSwitchedOn);  // 3
        else if (disable_voltage || quick_stop) setState(Cia402State::kSwitchOnDisabled);  // 7
        break;
      case Cia402State::kSwitchedOn:
        if (enable_op) setState(Cia402State::kOperationEnabled);  // 4
        else if (shutdown) setState(Cia402State::kReadyToSwitchOn);  // 6
        else if (disable_voltage || quick_stop) setState(Cia402State::kSwitchOnDisabled);  // 10
        break;
      case Cia402State::kOperationEnabled:
        if (switch_on) setState(Cia402State::kSwitchedOn);  // 5
        else if (shutdown) setState(Cia402State::kReadyToSwitchOn);  // 8
        else if (disable_voltage) setState(Cia402State::kSwitchOnDisabled);  // 9
        else if (quick_stop) setState(Cia402State::kQuickStopActive);  // 11
        break;
      case Cia402State::kQuickStopActive:
        if (disable_voltage) setState(Cia402State::kSwitchOnDisabled);  // 12
        break;
      case Cia402State::kFaultReactionActive: setState(Cia402State::kFault); break;  // 14
      case Cia402State::kFault:
        if ((c & 0x80) && !(last_cw_ & 0x80) && !refuse_reset_) {  // 15: rising edge of bit 7
          error_code_ = 0;
          setState(Cia402State::kSwitchOnDisabled);
        }
        break;
      default: break;
    }
  }
  void heartbeat() {
    if (hb_period_ <= 0 || mute_hb_) return;
    if (clock_.t - last_hb_ < hb_period_) return;
    last_hb_ = clock_.t;
    CanFrame h;
    h.id = cob::kHeartbeat + node_;
    h.len = 1;
    h.data[0] = nmt_;
    rx_.push_back(h);
  }

  uint32_t node_;
  ManualClock& clock_;
  double hb_period_;
  double last_hb_ = -1e9;
  uint8_t nmt_ = 0x7F;  // pre-operational after boot-up
  Cia402State state_ = Cia402State::kSwitchOnDisabled;
  uint8_t mode_display_ = 0;
  Rpdo rpdo_{0, 0x0002, 0, 0};
  uint16_t last_cw_ = 0;
  double velocity_ = 0;  // [counts/s]
  int64_t position_ = 0;
  double pos_ = 0;  // [counts], unrounded
  uint16_t error_code_ = 0;
  bool have_sync_ = false;
  double last_sync_ = 0;
  bool stalled_ = false, mute_tpdo_ = false, mute_hb_ = false, sdo_silent_ = false, refuse_reset_ = false,
       send_fails_ = false;
  std::pair<uint16_t, uint8_t> abort_{0, 0};
  std::map<std::pair<uint16_t, uint8_t>, uint32_t> objects_;
  int sdo_writes_ = 0;
  std::deque<CanFrame> rx_;
  std::vector<CanFrame> sent_;
  std::vector<Rpdo> rpdos_;
  std::vector<uint8_t> nmt_log_;
  std::vector<Cia402State> state_log_;
};

}  // namespace rotamag::motor::test
