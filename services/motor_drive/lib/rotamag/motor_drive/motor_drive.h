#pragma once
// The actuator-motor drive, DDS-free: the shared drive core (rotamag/drive_core/drive_core.h: modes, watchdog,
// setpoint validation frame, events, shutdown, hard per-output limits, port read-back) with the motor allocator
// (motor_allocator.h) and a MotorPort. One tick per loop period, single-threaded. In motor terms the core's
// "zero" is the safe state: retracted, not spinning (MotorPort::zero() holds there with the output disabled).
#include <cstdint>
#include <string>
#include <vector>

#include "rotamag/drive_core/drive_core.h"
#include "rotamag/motor_drive/magnet_setpoint.h"
#include "rotamag/motor_drive/motor_allocator.h"
#include "rotamag/motor_drive/motor_config.h"
#include "rotamag/motor_drive/motor_port.h"

namespace rotamag::motor {

using drive::DriveEvent;
using drive::DriveMode;
using drive::ControlResult;
using drive::SetpointResult;

// What rotamag/magnet/drive_status carries (idl/magnet.idl MagnetDriveStatus).
struct MotorDriveStatus {
  DriveMode mode = DriveMode::kIdle;
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  Vec3 target_position = Vec3::Zero();
  Vec3 rotation_axis = Vec3::UnitX();
  Vec3 target_rotation_axis = Vec3::UnitX();
  Quat orientation = Quat::Identity();
  double spin_angle = 0;
  double spin_rate = 0;
  double requested_spin_rate = 0;
  SpeedLaw speed_law = SpeedLaw::kConstant;
  bool retracting = true;
  bool at_retract = true;
  bool output_enabled = false;
  uint64_t ticks = 0;
  uint64_t accepted_setpoints = 0;
  uint64_t rejected_setpoints = 0;
  uint64_t watchdog_trips = 0;
  uint64_t workspace_guards = 0;
  uint64_t hard_clamps = 0;
  uint64_t port_errors = 0;
  std::string last_error;
};

class MotorDrive {
 public:
  // `port` must outlive the drive. Throws rotamag::ConfigError on a bad config.
  MotorDrive(const MotorDriveConfig& config, MotorPort& port);

  SetpointResult applySetpoint(const MagnetSetpoint& sp, double now);
  ControlResult applyControl(bool enable, const std::string& reason, double now);  // the operator's answer
  void tick(double now);
  void requestShutdown();
  bool shutdownRequested() const { return core_.shutdownRequested(); }
  bool shutdownComplete() const { return core_.shutdownComplete(); }

  DriveMode mode() const { return core_.mode(); }
  const MotorDriveStatus& status() const { return status_; }
  const MotorDriveConfig& config() const { return config_; }
  const MotorAllocator& allocator() const { return motor_; }
  const drive::DriveCore<MagnetSetpoint>& core() const { return core_; }
  bool measures() const { return core_.measures(); }

  void takeEvents(std::vector<DriveEvent>& out) { core_.takeEvents(out); }

 private:
  void updateStatus();

  MotorDriveConfig config_;
  MotorAllocator motor_;
  drive::DriveCore<MagnetSetpoint> core_;
  MotorDriveStatus status_;
};

}  // namespace rotamag::motor
