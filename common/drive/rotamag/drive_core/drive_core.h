#pragma once
// The drive core shared by the coil-current drive and the actuator-motor drive (issue 9), DDS-free: the mode
// state machine, the setpoint validation frame (count, report, heartbeat, gate by mode), the heartbeat
// watchdog, the shutdown ramp, fault handling, the hard per-output limits, event reporting, and the port's
// measured state. What differs between drives is the Allocator (allocator.h) and the Port (port.h).
// One tick per loop period, single-threaded, allocation-free in the loop (events aside, which are rare).
//
// State machine (DriveStatus.mode in idl/coil.idl; the motor drive uses the same values):
//   idle (1)      enabled, zero output requested (no setpoint yet, or setpoint enable = false); ramps to zero
//   running (2)   following the last valid enabled setpoint
//   watchdog (3)  no valid setpoint for watchdog_timeout while running: ramps to zero and holds; the next
//                 valid setpoint resumes running
//   disabled (0)  control enable = false (or start_enabled = false): ramps to zero, then writes the port's
//                 zero every tick; setpoints are checked but not applied
//   fault (4)     the port failed or a non-finite output appeared: zeros, latched until control enable
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "rotamag/drive_core/allocator.h"
#include "rotamag/drive_core/outputs.h"
#include "rotamag/drive_core/port.h"
#include "rotamag/drive_core/schedule_playback.h"

namespace rotamag::drive {

enum class DriveMode : uint8_t { kDisabled = 0, kIdle = 1, kRunning = 2, kWatchdog = 3, kFault = 4 };
const char* modeName(DriveMode m);

struct DriveEvent {
  // kMeasurement: the port's read failed or read at the end of its input range (the output is unaffected).
  // kStreamExpired: the streamed schedule ran out before the next tick (the drive was not scheduled for longer
  // than the horizon): the port went to its safe output; the drive resumes from there.
  enum class Kind { kRejected, kLimitChanged, kHardClamp, kWatchdog, kModeChanged, kPortError, kFault, kMeasurement,
                    kStreamExpired };
  Kind kind;
  bool error;           // true: report on health as an error; false: informational
  std::string message;
};

struct SetpointResult {
  bool accepted = false;  // valid
  bool applied = false;   // became the target (false when disabled, faulted or shutting down)
  std::string reason;     // why not accepted / not applied
};

// The answer to an operator DriveControl (issue 11): the drive's main publishes it on rotamag/operator/ack.
// A stop is never refused; an enable is refused while the drive shuts down (it would not run again).
struct ControlResult {
  bool accepted = false;
  std::string reason;     // why rejected (empty when accepted)
};

struct DriveCoreConfig {
  double watchdog_timeout = 0.5;    // [s] no valid setpoint for this long while running -> ramp to zero
  double shutdown_ramp_time = 0.2;  // [s] requestShutdown(): at zero within this time
  bool start_enabled = true;        // false: start disabled, wait for control enable
  // Streamed output (docs/drive.md "Streamed output"), used when the port acceptsSchedule() and the allocator
  // streams: every tick writes the next stream_horizon seconds of samples, stream_period apart (the loop period),
  // which the port plays on its own; past their end each output goes to safe_outputs. 0 = frames only.
  double stream_horizon = 0;        // [s]
  double stream_period = 1e-3;      // [s]
  SafeOutputs safe_outputs;         // what the port plays past the schedule's end (per output)
};

struct CoreStatus {
  DriveMode mode = DriveMode::kIdle;
  double limit_scale = 1;           // granted / requested of the last applied setpoint (1 = feasible)
  std::string limiting;             // what binds, empty when feasible
  OutputFrame outputs;              // last written to the port (zeros after zero())
  bool output_enabled = false;      // last `enabled` given to the port
  Measurement measured;             // last port read (valid = false if the port does not measure)
  uint64_t ticks = 0;
  uint64_t accepted_setpoints = 0;
  uint64_t rejected_setpoints = 0;
  uint64_t watchdog_trips = 0;
  uint64_t hard_clamps = 0;         // ticks where the final per-output clamp acted (should stay 0)
  uint64_t port_errors = 0;         // failed writes / zeros
  uint64_t read_errors = 0;         // failed reads
  bool streaming = false;           // the port plays streamed schedules (writeSchedule)
  uint64_t stream_expirations = 0;  // ticks that found the last schedule run out (a stall beyond the horizon)
  double longest_tick_gap = 0;      // [s] longest time between two ticks
  std::string last_error;
};

// The setpoint-independent part of the core. Use DriveCore<Setpoint> below.
class DriveCoreBase {
 public:
  // `allocator` and `port` must outlive the core. Throws std::invalid_argument on a bad config or allocator.
  DriveCoreBase(const DriveCoreConfig& config, Allocator& allocator, Port& port);
  virtual ~DriveCoreBase() = default;
  DriveCoreBase(const DriveCoreBase&) = delete;
  DriveCoreBase& operator=(const DriveCoreBase&) = delete;

  // Control: enable = false ramps to zero and disables; enable = true re-arms (clears a fault) to idle, and
  // the drive runs again only on the next valid setpoint, never on a stale one. Returns the operator's answer.
  ControlResult applyControl(bool enable, const std::string& reason, double now);
  // One loop period: watchdog, allocator step, finiteness, hard limits, exactly one port write (or zero),
  // then the port read when it measures. `now` is a monotonic time [s].
  void tick(double now);

  // SIGINT/SIGTERM: ramps to zero within config.shutdown_ramp_time, then zeros and disables.
  void requestShutdown();
  bool shutdownRequested() const { return shutdown_; }
  bool shutdownComplete() const { return shutdown_ && zero_written_; }

  DriveMode mode() const { return status_.mode; }
  const CoreStatus& status() const { return status_; }
  const DriveCoreConfig& config() const { return config_; }
  const OutputLimits& outputLimits(int i) const { return limits_[i]; }
  bool measures() const { return measures_; }  // the port reads back (queried once, at construction)
  bool streaming() const { return streaming_; }  // schedules are written (port and allocator stream, horizon > 0)
  const OutputSchedule& lastSchedule() const { return schedules_[written_]; }  // valid when streaming

  // Events since the last call (rejections, limit changes, watchdog, faults ...), oldest first.
  void takeEvents(std::vector<DriveEvent>& out);
  uint64_t droppedEvents() const { return dropped_events_; }

 protected:
  // The validation frame, in the order DriveCore::applySetpoint calls it.
  SetpointResult reject(const std::string& why);                // invalid: counted, reported, nothing changes
  bool admit(double now, SetpointResult& not_applied);          // valid: heartbeat; false if not to be applied
  SetpointResult idleBySetpoint();                              // valid, asks for zero
  SetpointResult rejectAdmitted(const std::string& why);        // valid but the allocator refused it
  SetpointResult running(const Grant& grant);                   // applied

 private:
  void setMode(DriveMode m, const std::string& why);
  void event(DriveEvent::Kind kind, bool error, std::string message);
  void fault(const std::string& why);
  void writeZero();
  void readPort(double now);
  void stepAllocator(double dt);
  void streamExpired(double now, double gap);
  void clampFrame(OutputFrame& f) const;

  DriveCoreConfig config_;
  Allocator& allocator_;
  Port& port_;
  std::array<OutputLimits, kMaxOutputs> limits_{};
  bool measures_ = false;

  bool operator_enabled_ = true;
  bool shutdown_ = false;
  bool zero_written_ = false;    // the last port call was zero()
  bool have_tick_ = false;
  double last_tick_ = 0;
  bool last_tick_clamped_ = false;
  bool have_setpoint_ = false;
  double last_valid_setpoint_ = 0;
  bool read_failing_ = false;
  OutputFrame frame_;            // scratch: this tick's outputs
  bool streaming_ = false;
  int stream_count_ = 0;         // samples per schedule
  std::array<OutputSchedule, 2> schedules_{};  // the one written last (written_) and the next (no copy per tick)
  int written_ = 0;
  bool schedule_live_ = false;   // schedules_[written_] is what the port is playing (not zeroed since)
  Measurement reading_;          // scratch: this tick's read

  CoreStatus status_;
  std::vector<DriveEvent> events_;
  uint64_t dropped_events_ = 0;
};

template <class Setpoint>
class DriveCore : public DriveCoreBase {
 public:
  DriveCore(const DriveCoreConfig& config, SetpointAllocator<Setpoint>& allocator, Port& port)
      : DriveCoreBase(config, allocator, port), allocator_(allocator) {}

  // Invalid setpoints are rejected with the reason and change nothing downstream. A valid setpoint is the
  // heartbeat, whatever it asks for; it becomes the target unless the drive is disabled, faulted or stopping.
  SetpointResult applySetpoint(const Setpoint& sp, double now) {
    const std::string why = allocator_.validate(sp);
    if (!why.empty()) return reject(why);
    SetpointResult not_applied;
    if (!admit(now, not_applied)) return not_applied;
    if (!allocator_.enables(sp)) return idleBySetpoint();
    Grant grant;
    try {
      grant = allocator_.apply(sp);
    } catch (const std::exception& e) {
      return rejectAdmitted(e.what());
    }
    return running(grant);
  }

 private:
  SetpointAllocator<Setpoint>& allocator_;
};

}  // namespace rotamag::drive
