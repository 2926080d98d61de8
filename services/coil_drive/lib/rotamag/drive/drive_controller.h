#pragma once
// The coil-current drive, DDS-free: the shared drive core (rotamag/drive_core/drive_core.h: modes, watchdog,
// setpoint validation frame, events, shutdown ramp, hard per-output limits, port read-back) with the coil
// allocator (coil_allocator.h: validated setpoints -> phase-continuous rotating field -> field-to-current
// allocation under current and voltage limits, seed ch.2 sec.4.1) and a CoilPort. One tick per loop period,
// single-threaded.
//
// State machine (DriveStatus.mode in idl/coil.idl): see drive_core.h. In coil terms: disabled writes exact
// zeros with the output disabled every tick (CoilPort::zero()); fault is a port error or a non-finite current.
#include <cstdint>
#include <string>
#include <vector>

#include "rotamag/config/coil_config.h"
#include "rotamag/control/field_allocation.h"
#include "rotamag/control/rotating_field.h"
#include "rotamag/drive/coil_allocator.h"
#include "rotamag/drive/coil_port.h"
#include "rotamag/drive/drive_config.h"
#include "rotamag/drive/setpoint.h"
#include "rotamag/drive_core/drive_core.h"

namespace rotamag::drive {

struct DriveStatusData {
  DriveMode mode = DriveMode::kIdle;
  Vec3 axis = Vec3::UnitZ();        // synthesised (after rate limiting)
  double angular_velocity = 0;      // [rad/s] synthesised
  double magnitude = 0;             // [T] synthesised, after limits
  double requested_magnitude = 0;   // [T] as set by the last applied setpoint
  double limit_scale = 1;           // granted / requested at the target (1 = feasible)
  std::string limiting;             // "current ch2", "voltage ch0", or empty when feasible
  double phase = 0;                 // [rad]
  Vec3 currents = Vec3::Zero();     // last commanded [A]
  Vec3 current_rates = Vec3::Zero();  // last commanded [A/s]
  bool output_enabled = false;      // last `enabled` given to the port
  bool currents_measured = false;   // the port measures and measured_currents holds its last valid reading
  Vec3 measured_currents = Vec3::Zero();  // [A] from the port (when currents_measured)
  uint32_t measured_out_of_range = 0;     // bit c: channel c read at the end of its input range
  double measured_at = 0;           // drive time [s] of that reading
  uint64_t ticks = 0;
  uint64_t accepted_setpoints = 0;
  uint64_t rejected_setpoints = 0;
  uint64_t watchdog_trips = 0;
  uint64_t feasibility_caps = 0;    // ticks where the present axis/Omega capped |B| below the target grant
  uint64_t hard_clamps = 0;         // ticks where the final per-channel clamp acted (should stay 0)
  uint64_t port_errors = 0;
  uint64_t read_errors = 0;
  std::string last_error;
};

// The allocator of a coil system under the drive's allocation margin.
FieldAllocator makeDriveAllocator(const CoilConfig& coils, const DriveConfig& drive);

class DriveController {
 public:
  // `allocator` and `port` must outlive the controller. Throws std::invalid_argument on a bad config.
  DriveController(const DriveConfig& config, const FieldAllocator& allocator, CoilPort& port);

  // `now` is a monotonic time [s]. Invalid setpoints are rejected with the reason; the target is unchanged.
  SetpointResult applySetpoint(const FieldSetpoint& sp, double now);
  // DriveControl: enable = false ramps to zero and disables; enable = true re-arms (clears a fault) to idle.
  ControlResult applyControl(bool enable, const std::string& reason, double now);  // the operator's answer
  // One loop period: watchdog, synthesis, allocation, clamp, port write, port read. One write per tick.
  void tick(double now);

  // SIGINT/SIGTERM: ramps to zero within config.shutdown_ramp_time, then zeros and disables.
  void requestShutdown();
  bool shutdownRequested() const { return core_.shutdownRequested(); }
  bool shutdownComplete() const { return core_.shutdownComplete(); }

  DriveMode mode() const { return core_.mode(); }
  const DriveStatusData& status() const { return status_; }
  bool measures() const { return core_.measures(); }  // the port reads its currents back
  const RotatingFieldSynthesizer& synthesizer() const { return coil_.synthesizer(); }
  const DriveConfig& config() const { return config_; }
  const FieldAllocator& allocator() const { return coil_.allocator(); }
  const Mat3& ampPerField() const { return coil_.ampPerField(); }
  const DriveCore<FieldSetpoint>& core() const { return core_; }

  // Events since the last call (rejections, limit changes, watchdog, faults ...), oldest first.
  void takeEvents(std::vector<DriveEvent>& out) { core_.takeEvents(out); }
  uint64_t droppedEvents() const { return core_.droppedEvents(); }

 private:
  void updateStatus();

  DriveConfig config_;
  CoilAllocator coil_;
  DriveCore<FieldSetpoint> core_;
  DriveStatusData status_;
};

}  // namespace rotamag::drive
