#pragma once
// A motor drive on a recording port with a fixed 1 kHz clock (tests of the actuator-motor drive).
#include <memory>

#include "rotamag/motor_drive/motor_drive.h"
#include "rotamag/motor_drive/recording_motor_port.h"

namespace rotamag::motor::test {

struct MotorRig {
  explicit MotorRig(const MotorDriveConfig& c = MotorDriveConfig(), std::size_t history = 200000)
      : cfg(c), port(c.retract_position, history), drive(cfg, port) {}

  double dt() const { return 1.0 / cfg.rate_hz; }
  void tick(int n = 1) {
    for (int i = 0; i < n; ++i) {
      drive.tick(now);
      now += dt();
    }
  }
  // Ticks n times, sending `sp` before every tick (a planner streaming at the loop rate).
  void stream(const MagnetSetpoint& sp, int n) {
    for (int i = 0; i < n; ++i) {
      drive.applySetpoint(sp, now);
      tick();
    }
  }
  const MagnetCommandData& cmd() const { return port.last().cmd; }

  MotorDriveConfig cfg;
  RecordingMotorPort port;
  MotorDrive drive;
  double now = 0;
};

inline MagnetSetpoint setpoint(const Vec3& p, const Vec3& axis, double omega, uint8_t law = 0) {
  MagnetSetpoint sp;
  sp.device_id = "capsule";
  sp.position = p;
  sp.rotation_axis = axis;
  sp.angular_velocity = omega;
  sp.speed_law = law;
  sp.enable = true;
  return sp;
}

}  // namespace rotamag::motor::test
