#include "rotamag/motor_drive/motor_drive.h"

namespace rotamag::motor {
namespace {

// validate() before anything is built from the config, so a bad value is reported by its key.
const MotorDriveConfig& validated(const MotorDriveConfig& c) {
  validate(c);
  return c;
}

}  // namespace

MotorDrive::MotorDrive(const MotorDriveConfig& config, MotorPort& port)
    : config_(validated(config)), motor_(config_), core_(config_.coreConfig(), motor_, port) {
  updateStatus();
}

SetpointResult MotorDrive::applySetpoint(const MagnetSetpoint& sp, double now) {
  SetpointResult r = core_.applySetpoint(sp, now);
  updateStatus();
  return r;
}

ControlResult MotorDrive::applyControl(bool enable, const std::string& reason, double now) {
  const ControlResult r = core_.applyControl(enable, reason, now);
  updateStatus();
  return r;
}

void MotorDrive::tick(double now) {
  core_.tick(now);
  updateStatus();
}

void MotorDrive::requestShutdown() {
  core_.requestShutdown();
  updateStatus();
}

void MotorDrive::updateStatus() {
  const drive::CoreStatus& c = core_.status();
  MotorDriveStatus& s = status_;
  s.mode = c.mode;
  // What was commanded (after the core's last line of defence), or the hold command after a zero().
  if (c.output_enabled) {
    for (int i = 0; i < 3; ++i) {
      s.position[i] = c.outputs.value[kOutPosition + i];
      s.velocity[i] = c.outputs.rate[kOutPosition + i];
    }
    s.spin_rate = c.outputs.rate[kOutSpin];
  } else {
    s.position = config_.retract_position;
    s.velocity.setZero();
    s.spin_rate = 0;
  }
  s.orientation = motor_.orientation();
  s.rotation_axis = motor_.rotationAxis();
  s.spin_angle = motor_.spinAngle();
  s.target_position = motor_.targetPosition();
  s.target_rotation_axis = motor_.targetAxis();
  s.requested_spin_rate = motor_.requestedSpinRate();
  s.speed_law = motor_.speedLaw();
  s.retracting = motor_.retracting();
  s.at_retract = motor_.atZero();
  s.output_enabled = c.output_enabled;
  s.ticks = c.ticks;
  s.accepted_setpoints = c.accepted_setpoints;
  s.rejected_setpoints = c.rejected_setpoints;
  s.watchdog_trips = c.watchdog_trips;
  s.workspace_guards = motor_.workspaceGuards();
  s.hard_clamps = c.hard_clamps;
  s.port_errors = c.port_errors;
  if (s.last_error != c.last_error) s.last_error = c.last_error;
}

}  // namespace rotamag::motor
