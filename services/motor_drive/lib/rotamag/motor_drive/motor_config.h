#pragma once
// Actuator-motor drive configuration (deploy/config/motor_drive.yaml), validated on load: errors name the file,
// the line, the key and the reason, and are thrown as rotamag::ConfigError. docs/drive.md "Motor drive".
#include <string>

#include "rotamag/drive_core/drive_core.h"
#include "rotamag/motor_drive/cia402_axis.h"
#include "rotamag/util/types.h"

namespace rotamag::motor {

struct MotorDriveConfig {
  std::string port = "sim";            // sim (rotamag/magnet/command) | canopen (CiA 402 spin axis + robot arm)
  double rate_hz = 1000;               // loop rate = rotamag/magnet/command rate
  double status_rate_hz = 50;          // rotamag/magnet/drive_status rate
  double watchdog_timeout = 0.08;      // [s] no valid setpoint for this long while running -> retract (4 setpoint
                                       // periods at 50 Hz: planner loss acted on within 100 ms, issue 12)
  double shutdown_ramp_time = 8.0;     // [s] SIGINT/SIGTERM: retracted and stopped within this (>= the worst case)
  bool start_enabled = true;

  // The magnet in its holder (holder frame). Must match the plant's rotating_dipole (or the real holder).
  Vec3 holder_spin_axis = Vec3::UnitX();     // axis the spin motor turns the magnet about
  Vec3 holder_moment_direction = Vec3::UnitZ();  // dipole direction at spin angle 0 (perpendicular part used)

  // Motor and arm limits.
  double max_spin_rate = 2 * kPi * 20;  // [rad/s] |Omega| (setpoints above are rejected)
  double max_spin_acceleration = 500;   // [rad/s^2]
  double max_speed = 0.05;              // [m/s] magnet centre
  double max_acceleration = 0.2;        // [m/s^2]
  double max_axis_rate = 1.0;           // [rad/s] turn of the rotation axis

  // Where the magnet may be commanded: inside the box, and at least min_clearance from the device workspace box
  // (the tank/floor the device moves in).
  Vec3 workspace_min{-0.15, -0.15, 0.05};
  Vec3 workspace_max{0.15, 0.15, 0.30};
  Vec3 device_workspace_min{-0.10, -0.10, -0.05};
  Vec3 device_workspace_max{0.10, 0.10, 0.0};
  double min_clearance = 0.04;          // [m] magnet centre to the device workspace box

  // Safe state (a stopped magnet pulls hardest, ch.4 before eq 22): go here, spinning at retract_spin_rate on
  // the way, and stop the spin only here. Spinning far above the device's step-out, the device's moment stands
  // nearly still and the force averaged over a revolution vanishes (ch.4 eq 22; ch.6: "spinning an actuator magnet
  // well above the step-out frequency ... the time-averaged applied magnetic force drops to zero"), so the magnet
  // never backs away from the device as a stopped, attracting magnet. 0 = brake at once (the magnet stops where it
  // is and rises still).
  Vec3 retract_position{0.0, 0.0, 0.28};
  double retract_spin_rate = max_spin_rate;  // [rad/s] |Omega| while retracting; <= max_spin_rate
  Vec3 initial_rotation_axis = Vec3::UnitX();  // world spin axis at start (the holder's pose at the retract point)

  // Streamed output (docs/drive.md "Streamed output"), with a port that plays schedules (the sim port): every
  // command carries the next stream_horizon of samples, stream_period apart. Past them the magnet keeps spinning at
  // the last rate (ch.4 eq 22: the mean force of a magnet spinning above step-out is a fraction of the static
  // force, decaying ~1/omega), holds its orientation, and moves to retract_position at <= limits.max_speed per
  // axis. stream_horizon 0 = plain commands.
  double stream_horizon = 0.12;         // [s]
  double stream_period = 0.004;         // [s] a multiple of the loop period

  // ch.5 law: direction from the magnet to the device (world), projected onto the spin plane. MagnetSetpoint
  // carries no device position; the device lies below the magnet by default.
  Vec3 law_device_direction = -Vec3::UnitZ();

  // port: canopen (docs/drive.md "canopen port"): the CAN interface, the spin axis and the arm.
  std::string can_interface = "can0";
  Cia402Config canopen;
  std::string arm = "none";             // none: fixed mount (the only arm of this build; robot_arm.h is the seam)

  drive::DriveCoreConfig coreConfig() const;
};

// Worst-case time [s] from anywhere in the workspace at full speed to retracted and stopped (trapezoid profile;
// then the spin brakes from retract_spin_rate at the retract point; with retract_spin_rate 0 the spin brakes
// from max_spin_rate on the way).
double worstCaseRetractTime(const MotorDriveConfig& c);

// Distance [m] from p to the device workspace box (0 inside).
double deviceClearance(const MotorDriveConfig& c, const Vec3& p);

// Throws rotamag::ConfigError if a value is out of range (names the key).
void validate(const MotorDriveConfig& cfg, const std::string& source = "motor drive config");

MotorDriveConfig loadMotorDriveConfig(const std::string& path);

}  // namespace rotamag::motor
