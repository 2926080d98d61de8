#pragma once
// A spin motor on a CANopen servo drive with the CiA 402 device profile, the master side (docs/drive.md
// "canopen port"). Tick-driven and non-blocking: cycle() is called once per drive loop period; it reads what
// the drive sent, supervises it, and sends this cycle's frames (RPDO1, then SYNC).
//
// Start-up: NMT enter pre-operational -> SDO expedited downloads of the fixed PDO mapping below (and the
// heartbeat producer time, quick-stop deceleration and option code, profile ramps in pv) -> NMT start ->
// the CiA 402 state machine by controlword: Switch on disabled --0x06--> Ready to switch on --0x07-->
// Switched on --0x0F--> Operation enabled, then the target velocity every cycle.
//
// Fixed PDO mapping (node id n; RPDOs act on the next SYNC, TPDOs are sent on every SYNC, transmission type 1):
//   RPDO1 0x200+n  controlword 0x6040 u16 | modes of operation 0x6060 i8 | target velocity 0x60FF i32   (7 bytes)
//   TPDO1 0x180+n  statusword 0x6041 u16  | modes display 0x6061 i8      | position actual 0x6064 i32   (7 bytes)
//   TPDO2 0x280+n  velocity actual 0x606C i32 | error code 0x603F u16                                    (6 bytes)
//   SYNC 0x080 (this master), EMCY 0x080+n, heartbeat 0x700+n, SDO 0x600+n / 0x580+n, NMT 0x000.
//
// Faults (latched, with the reason; no enable and no velocity until requestFaultReset()): the drive's
// statusword Fault / Fault reaction active, an EMCY with a non-zero error code, the following error
// |(phi_cmd - phi_cmd0) - (phi_meas - phi_meas0)| > following_error_window for longer than following_error_time
// while Operation enabled (phi_*0 latched on entering it: velocity mode does not fix the absolute phase), no
// TPDO1 for feedback_timeout, leaving Operation enabled while asked to run (safe torque off, under-voltage),
// no heartbeat for heartbeat_timeout or a heartbeat that is not "operational",
// an SDO abort or timeout, not reaching Operation enabled within enable_timeout, a failed send. While faulted
// or not enabled, every cycle sends controlword quick stop (0x0002) with target velocity 0. The reset restarts
// from NMT, and if the drive itself is in Fault sends the controlword bit 7 rising edge (0x0000 then 0x0080).
#include <cstdint>
#include <string>

#include "rotamag/motor_drive/can_transport.h"

namespace rotamag::motor {

// The CiA 402 power state machine, decoded from the statusword (bits 0-3, 5, 6).
enum class Cia402State : uint8_t {
  kNotReadyToSwitchOn,
  kSwitchOnDisabled,
  kReadyToSwitchOn,
  kSwitchedOn,
  kOperationEnabled,
  kQuickStopActive,
  kFaultReactionActive,
  kFault,
  kUnknown,  // no statusword yet
};
Cia402State decodeStatusword(uint16_t statusword);
const char* stateName(Cia402State s);

// Controlword commands (CiA 402; bit 7 = fault reset on its rising edge).
namespace cw {
inline constexpr uint16_t kShutdown = 0x0006;
inline constexpr uint16_t kSwitchOn = 0x0007;
inline constexpr uint16_t kEnableOperation = 0x000F;
inline constexpr uint16_t kDisableVoltage = 0x0000;
inline constexpr uint16_t kQuickStop = 0x0002;
inline constexpr uint16_t kFaultReset = 0x0080;
}  // namespace cw

// CANopen communication object ids (CiA 301 predefined connection set).
namespace cob {
inline constexpr uint32_t kNmt = 0x000, kSync = 0x080, kEmcy = 0x080, kTpdo1 = 0x180, kRpdo1 = 0x200,
                          kTpdo2 = 0x280, kSdoTx = 0x580, kSdoRx = 0x600, kHeartbeat = 0x700;
}  // namespace cob

inline constexpr uint8_t kModeProfileVelocity = 3;            // 0x6060 value
inline constexpr uint8_t kModeCyclicSynchronousVelocity = 9;  // 0x6060 value

struct Cia402Config {
  int node_id = 1;                       // 1..127
  uint8_t mode = kModeCyclicSynchronousVelocity;  // 9 csv | 3 pv
  bool configure_pdos = true;            // write the fixed mapping by SDO at start (false: the drive holds it)
  double counts_per_rev = 16384;         // position actual 0x6064 increments per magnet revolution (after gearing)
  double encoder_offset = 0;             // 0x6064 counts at spin angle 0 (dipole along magnet.moment_direction)
  double velocity_units_per_count = 1;   // 0x60FF/0x606C units per (count/s)
  double following_error_window = 0.5;   // [rad]
  double following_error_time = 0.05;    // [s] beyond the window this long -> fault
  double feedback_timeout = 0.02;        // [s] no TPDO1 this long -> fault
  double heartbeat_period = 0.1;         // [s] producer time written to 0x1017 (0 = the drive sends none)
  double heartbeat_timeout = 0.3;        // [s] (0 = not monitored)
  double enable_timeout = 1.0;           // [s] start-up / enable / fault reset must complete within this
  double sdo_timeout = 0.05;             // [s] per SDO download
  double quick_stop_deceleration = 1000; // [rad/s^2] 0x6085 (and pv's profile ramps 0x6083/0x6084)
  double profile_acceleration = 500;     // [rad/s^2] pv only (0x6083, 0x6084)
};

// "" if `c` is usable, else "<key>: <why>" (keys as in motor_drive.yaml's canopen section).
std::string cia402ConfigError(const Cia402Config& c);

class Cia402Axis {
 public:
  // Drive-profile summary of the axis: disabled (not yet started, or not asked to run), ready (communicating,
  // power stage not enabled), enabled (Operation enabled in the configured mode), fault (latched).
  enum class AxisState : uint8_t { kDisabled, kReady, kEnabled, kFault };

  // `transport` must outlive the axis. Throws std::invalid_argument on a bad config (names the key).
  Cia402Axis(const Cia402Config& config, CanTransport& transport);

  // One loop period at `now` [s, monotonic]: `enable` = run at `spin_rate` [rad/s]; `spin_angle` [rad] is the
  // commanded (integrated) angle the following error is taken against.
  void cycle(double now, bool enable, double spin_angle, double spin_rate);
  // The explicit fault reset: clears a latched fault and restarts from NMT (with the bit-7 edge if the drive is
  // in Fault). No effect when not faulted.
  void requestFaultReset();

  AxisState state() const;
  Cia402State driveState() const { return drive_state_; }
  bool faulted() const { return fault_; }
  const std::string& faultReason() const { return fault_reason_; }
  uint64_t faults() const { return faults_; }

  // Feedback (valid once the first TPDO1 arrived).
  bool hasFeedback() const { return have_position_; }
  uint64_t feedbackCount() const { return feedback_count_; }  // TPDO1s received
  double measuredAngle() const;   // [rad], continuous (32-bit counter wraps unwrapped)
  double measuredRate() const;    // [rad/s] from velocity actual (NaN before the first TPDO2)
  double followingError() const { return following_error_; }
  uint16_t errorCode() const { return error_code_; }

  // Encoder counts <-> spin angle (the config's scale and offset).
  double countsToAngle(double counts) const;
  double angleToCounts(double angle) const;
  int32_t rateToVelocityUnits(double rate) const;

  const Cia402Config& config() const { return config_; }

 private:
  enum class Comm : uint8_t { kBoot, kConfiguring, kStarting, kOperational };
  struct SdoWrite {
    uint16_t index;
    uint8_t sub;
    uint8_t size;  // 1, 2, 4
    uint32_t value;
  };

  void receiveAll(double now);
  void handle(const CanFrame& f, double now);
  void supervise(double now, bool enable, double spin_angle);
  void sendCycle(double now, bool enable, double spin_rate);
  void send(const CanFrame& f);
  void sendNmt(uint8_t command);
  void sendSdo(const SdoWrite& w);
  void trip(const std::string& why);
  void buildSdoList();

  Cia402Config config_;
  CanTransport& transport_;
  SdoWrite sdo_list_[40];
  int sdo_count_ = 0;

  Comm comm_ = Comm::kBoot;
  int sdo_next_ = 0;
  bool sdo_waiting_ = false;
  double sdo_sent_at_ = 0;
  double phase_since_ = 0;       // start of the present start-up / enable / reset phase
  bool enable_wanted_ = false;
  bool was_enabled_ = false;     // enabled as asked at the last cycle

  Cia402State drive_state_ = Cia402State::kUnknown;
  uint8_t mode_display_ = 0;
  bool reset_pending_ = false;   // send the bit-7 edge when the drive reports Fault
  int reset_step_ = 0;           // 0: bit 7 low sent next, 1: bit 7 high
  bool fault_ = false;
  std::string fault_reason_;
  uint64_t faults_ = 0;

  bool have_position_ = false;
  int32_t last_counts_ = 0;
  int64_t position_ = 0;         // unwrapped counts
  double velocity_actual_ = 0;
  bool have_velocity_ = false;
  uint16_t error_code_ = 0;
  uint64_t feedback_count_ = 0;
  double last_feedback_ = 0;
  double last_heartbeat_ = 0;
  bool heartbeat_seen_ = false;

  bool tracking_ = false;        // following error referenced (Operation enabled)
  double cmd_ref_ = 0, meas_ref_ = 0;
  double sent_angle_ = 0;        // commanded angle at the last SYNC (what the next feedback answers)
  double following_error_ = 0;
  bool beyond_ = false;
  double beyond_since_ = 0;
};

const char* axisStateName(Cia402Axis::AxisState s);

}  // namespace rotamag::motor
