// The actuator-motor drive on the drive core: the safe state (watchdog, disable, setpoint stop, shutdown, fault
// all end retracted with the spin at zero; on the way the magnet spins at retract.spin_rate, ch.4 eq 22), the
// port's zero, and the configuration file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <string>
#include <unistd.h>

#include "motor_rig.h"
#include "rotamag/config/coil_config.h"  // ConfigError
#include "rotamag/motor_drive/motor_config.h"

namespace rotamag::motor {
namespace {

using test::MotorRig;
using test::setpoint;

const Vec3 kWork(0.1, 0.08, 0.09);  // low and off-centre: a long way from the retract point

// Streams setpoints until the magnet is at kWork spinning at omega.
void runToWork(MotorRig& rig, double omega) {
  rig.stream(setpoint(kWork, Vec3::UnitY(), omega), 6000);
  ASSERT_EQ(rig.drive.mode(), DriveMode::kRunning);
  ASSERT_EQ(rig.cmd().position, kWork);
  ASSERT_DOUBLE_EQ(rig.cmd().spin_rate, omega);
}

// Ticks up to `budget` seconds; returns the time until the allocator is at the safe state (-1: never), and
// checks the limits on the way.
struct RetractSpin {
  double max = 0, min = 0;  // [rad/s] commanded spin rate while on the way to the retract point
};
double ticksUntilRetracted(MotorRig& rig, double budget, RetractSpin* spin = nullptr) {
  const double t0 = rig.now;
  Vec3 v_prev = rig.cmd().velocity;
  double w_prev = rig.cmd().spin_rate;
  double done = -1;
  for (int k = 0; k < static_cast<int>(budget / rig.dt()); ++k) {
    rig.tick();
    const MagnetCommandData& c = rig.cmd();
    EXPECT_LE(c.velocity.norm(), rig.cfg.max_speed * (1 + 1e-12));
    EXPECT_LE((c.velocity - v_prev).norm(), rig.cfg.max_acceleration * rig.dt() * (1 + 1e-9));
    EXPECT_LE(std::abs(c.spin_rate - w_prev), rig.cfg.max_spin_acceleration * rig.dt() * (1 + 1e-12));
    EXPECT_GE(deviceClearance(rig.cfg, c.position), rig.cfg.min_clearance);
    v_prev = c.velocity;
    w_prev = c.spin_rate;
    if (spin != nullptr && c.position != rig.cfg.retract_position) {
      spin->max = std::max(spin->max, c.spin_rate);
      spin->min = std::min(spin->min, c.spin_rate);
    }
    if (done < 0 && rig.drive.allocator().atZero()) done = rig.now - t0;
  }
  return done;
}

TEST(MotorDrive, StartsRetractedAndIdle) {
  MotorRig rig;
  rig.tick(10);
  EXPECT_EQ(rig.drive.mode(), DriveMode::kIdle);
  EXPECT_EQ(rig.cmd().position, rig.cfg.retract_position);
  EXPECT_EQ(rig.cmd().spin_rate, 0);
  EXPECT_TRUE(rig.drive.status().at_retract);
}

TEST(MotorDrive, WatchdogSpinsUpRetractsAndBrakesAtTheRetractPoint) {
  MotorRig rig;
  runToWork(rig, 100);
  // The planner stops talking: after watchdog_timeout the drive retracts spinning at retract.spin_rate (ch.4
  // eq 22), in the sense it had, and brakes the spin at the retract point.
  const double budget = rig.cfg.watchdog_timeout + worstCaseRetractTime(rig.cfg) + 0.5;
  RetractSpin spin;
  const double t = ticksUntilRetracted(rig, budget, &spin);
  EXPECT_DOUBLE_EQ(spin.max, rig.cfg.retract_spin_rate);
  EXPECT_GE(spin.min, 0.0) << "the spin passed through zero (a standing magnet) on the way";
  EXPECT_EQ(rig.drive.mode(), DriveMode::kWatchdog);
  EXPECT_EQ(rig.drive.status().watchdog_trips, 1u);
  ASSERT_GT(t, rig.cfg.watchdog_timeout);
  EXPECT_LE(t, rig.cfg.watchdog_timeout + worstCaseRetractTime(rig.cfg));
  EXPECT_EQ(rig.cmd().position, rig.cfg.retract_position);
  EXPECT_EQ(rig.cmd().spin_rate, 0);
  EXPECT_TRUE(rig.drive.status().at_retract);
  EXPECT_TRUE(rig.drive.status().retracting);
  EXPECT_DOUBLE_EQ(rig.drive.status().requested_spin_rate, 100);  // the watchdog keeps what was asked
  EXPECT_EQ(rig.drive.status().hard_clamps, 0u);
  // The next valid setpoint resumes.
  rig.stream(setpoint(kWork, Vec3::UnitY(), 20), 10);
  EXPECT_EQ(rig.drive.mode(), DriveMode::kRunning);
  EXPECT_GT(rig.cmd().spin_rate, 0);
}

// Issue 12: with the shipped timing (deploy/config/motor_drive.yaml) the loss of the planner is acted on within
// 100 ms of its last setpoint: the watchdog trips, the spin starts rising to retract.spin_rate and the magnet starts
// moving away towards the retract point (a magnet stopped near the device pulls hardest; one spinning far above
// step-out barely pulls at all, ch.4 eq 22).
TEST(MotorDrive, ShippedTimingActsOnPlannerLossWithin100ms) {
  MotorRig rig(loadMotorDriveConfig(std::string(ROTAMAG_SOURCE_DIR) + "/deploy/config/motor_drive.yaml"));
  ASSERT_LE(rig.cfg.watchdog_timeout, 0.1);
  double last_setpoint = 0;
  for (int k = 0; k < 300; ++k) {  // 6 s at 50 Hz: there and spinning at 30 rad/s
    rig.drive.applySetpoint(setpoint(kWork, Vec3::UnitY(), 30), rig.now);
    last_setpoint = rig.now;
    rig.tick(20);
  }
  ASSERT_EQ(rig.drive.mode(), DriveMode::kRunning);
  ASSERT_EQ(rig.cmd().position, kWork);
  ASSERT_DOUBLE_EQ(rig.cmd().spin_rate, 30);
  ASSERT_EQ(rig.drive.status().watchdog_trips, 0u);
  const double d0 = (kWork - rig.cfg.retract_position).norm();
  double acted_at = -1;
  for (int k = 0; k < 1000 && acted_at < 0; ++k) {
    rig.tick();
    const bool spinning_up = rig.cmd().spin_rate > 30;  // towards retract.spin_rate, far above step-out
    const bool leaving = (rig.cmd().position - rig.cfg.retract_position).norm() < d0;
    if (spinning_up && leaving) acted_at = rig.now - last_setpoint;
  }
  ASSERT_GT(acted_at, 0) << "the planner's loss was never acted on";
  std::printf("planner loss acted on %.3f s after the last setpoint (watchdog %.3f s)\n", acted_at,
              rig.cfg.watchdog_timeout);
  EXPECT_GT(acted_at, rig.cfg.watchdog_timeout);  // the watchdog, not something earlier, acted
  EXPECT_LE(acted_at, 0.100);
  EXPECT_EQ(rig.drive.mode(), DriveMode::kWatchdog);
  EXPECT_EQ(rig.drive.status().watchdog_trips, 1u);
}

TEST(MotorDrive, SetpointStopRetractsAndForgetsTheRequest) {
  MotorRig rig;
  runToWork(rig, -50);
  MagnetSetpoint stop = setpoint(kWork, Vec3::UnitY(), -50);
  stop.enable = false;
  rig.drive.applySetpoint(stop, rig.now);
  EXPECT_EQ(rig.drive.mode(), DriveMode::kIdle);
  RetractSpin spin;
  EXPECT_GT(ticksUntilRetracted(rig, worstCaseRetractTime(rig.cfg) + 0.1, &spin), 0);
  EXPECT_DOUBLE_EQ(spin.min, -rig.cfg.retract_spin_rate) << "spinning backwards, it retracts spinning backwards";
  EXPECT_LE(spin.max, 0.0);
  EXPECT_EQ(rig.cmd().position, rig.cfg.retract_position);
  EXPECT_EQ(rig.cmd().spin_rate, 0);
  EXPECT_EQ(rig.drive.status().requested_spin_rate, 0);
}

TEST(MotorDrive, DisableRetractsThenHoldsThePortZero) {
  MotorRig rig;
  runToWork(rig, 80);
  rig.drive.applyControl(false, "operator", rig.now);
  EXPECT_EQ(rig.drive.mode(), DriveMode::kDisabled);
  // Still commanding (enabled) on the way: the retract is the allocator's ramp, not a jump.
  rig.tick();
  EXPECT_FALSE(rig.port.last().zero_call);
  EXPECT_GT(ticksUntilRetracted(rig, worstCaseRetractTime(rig.cfg) + 0.1), 0);
  rig.tick(5);
  // At the safe state the drive writes the port's zero every tick: hold at the retract point, no spin.
  EXPECT_TRUE(rig.port.last().zero_call);
  EXPECT_EQ(rig.cmd().position, rig.cfg.retract_position);
  EXPECT_EQ(rig.cmd().spin_rate, 0);
  EXPECT_FALSE(rig.cmd().enabled);
  // Setpoints are checked but not applied while disabled.
  const SetpointResult r = rig.drive.applySetpoint(setpoint(kWork, Vec3::UnitY(), 10), rig.now);
  EXPECT_TRUE(r.accepted);
  EXPECT_FALSE(r.applied);
  rig.tick(100);
  EXPECT_EQ(rig.cmd().position, rig.cfg.retract_position);
}

TEST(MotorDrive, ShutdownCompletesRetractedWithinTheRampTime) {
  MotorRig rig;
  runToWork(rig, 120);
  rig.drive.requestShutdown();
  const double t0 = rig.now;
  while (!rig.drive.shutdownComplete() && rig.now - t0 < rig.cfg.shutdown_ramp_time + 1) rig.tick();
  ASSERT_TRUE(rig.drive.shutdownComplete());
  EXPECT_LE(rig.now - t0, rig.cfg.shutdown_ramp_time);
  EXPECT_TRUE(rig.port.last().zero_call);
  EXPECT_EQ(rig.cmd().position, rig.cfg.retract_position);
  EXPECT_EQ(rig.cmd().spin_rate, 0);
}

TEST(MotorDrive, PortErrorFaultsToThePortZero) {
  MotorRig rig;
  runToWork(rig, 30);
  rig.port.failNext(1);
  rig.tick();
  EXPECT_EQ(rig.drive.mode(), DriveMode::kFault);
  rig.tick(3);
  EXPECT_TRUE(rig.port.last().zero_call);
  EXPECT_EQ(rig.cmd().position, rig.cfg.retract_position);
  EXPECT_EQ(rig.cmd().spin_rate, 0);
  // Re-armed at the safe state; runs again only on a new setpoint, from where the port was told to be.
  rig.drive.applyControl(true, "re-arm", rig.now);
  rig.tick(10);
  EXPECT_EQ(rig.drive.mode(), DriveMode::kIdle);
  EXPECT_EQ(rig.cmd().position, rig.cfg.retract_position);
}

TEST(MotorDrive, OutputLimitsAreExposedPerOutput) {
  MotorRig rig;
  const auto& core = rig.drive.core();
  EXPECT_DOUBLE_EQ(core.outputLimits(kOutPosition + 2).max_abs, 0.30);
  EXPECT_DOUBLE_EQ(core.outputLimits(kOutPosition).max_abs_rate, rig.cfg.max_speed);
  EXPECT_EQ(core.outputLimits(kOutSpin).max_abs, drive::kUnbounded);
  EXPECT_DOUBLE_EQ(core.outputLimits(kOutSpin).max_abs_rate, rig.cfg.max_spin_rate);
  EXPECT_STREQ(core.outputLimits(kOutSpin).quantity, "spin rate");
}

std::string writeTemp(const std::string& text) {
  char name[] = "/tmp/rotamag_motor_cfg_XXXXXX";
  const int fd = mkstemp(name);
  close(fd);
  std::ofstream(name) << text;
  return name;
}

TEST(MotorConfig, ShippedFileLoadsWithTheDocumentedDefaults) {
  const MotorDriveConfig c = loadMotorDriveConfig(std::string(ROTAMAG_SOURCE_DIR) + "/deploy/config/motor_drive.yaml");
  const MotorDriveConfig d;
  EXPECT_DOUBLE_EQ(c.max_spin_rate, 125.66);
  EXPECT_DOUBLE_EQ(c.max_speed, d.max_speed);
  EXPECT_EQ(c.retract_position, d.retract_position);
  // The shipped workspace covers the rigs of deploy/config (tank floor and lumens), wider than the built-in one.
  EXPECT_EQ(c.workspace_min, Vec3(-0.40, -0.40, 0.05));
  EXPECT_EQ(c.workspace_max, Vec3(0.40, 0.40, 0.40));
  EXPECT_EQ(c.device_workspace_max, Vec3(0.30, 0.30, 0.0));
  EXPECT_EQ(c.holder_spin_axis, d.holder_spin_axis);
  EXPECT_DOUBLE_EQ(c.retract_spin_rate, 125.0);
  EXPECT_GE(c.shutdown_ramp_time, worstCaseRetractTime(c));
}

// retract.spin_rate left out: as fast as the motor may spin; 0 brakes at once (the magnet rises standing still).
TEST(MotorConfig, RetractSpinRateDefaultsToTheMotorLimitAndZeroBrakes) {
  const std::string unset = writeTemp("limits: {max_spin_rate: 60}\nretract: {position: [0, 0, 0.28]}\n");
  EXPECT_DOUBLE_EQ(loadMotorDriveConfig(unset).retract_spin_rate, 60.0);
  std::remove(unset.c_str());
  MotorDriveConfig cfg;
  cfg.retract_spin_rate = 0;
  MotorRig rig(cfg);
  runToWork(rig, 100);
  rig.drive.applyControl(false, "operator", rig.now);
  rig.tick(static_cast<int>(0.25 / rig.dt()));  // 100 rad/s braked at 500 rad/s^2: 0.2 s
  EXPECT_EQ(rig.cmd().spin_rate, 0);
  EXPECT_GT((rig.cmd().position - rig.cfg.retract_position).norm(), 0.05) << "still on the way, standing";
  EXPECT_GT(ticksUntilRetracted(rig, worstCaseRetractTime(rig.cfg) + 0.1), 0);
}

TEST(MotorConfig, BadKeysAndValuesNameTheKey) {
  struct Case {
    const char* yaml;
    const char* key;
  };
  for (const Case& c : {Case{"limits: {max_sped: 0.1}\n", "max_sped"}, Case{"limits: {max_speed: -1}\n", "limits.max_speed"},
                        Case{"retract: {position: [0, 0, 0.01]}\n", "retract.position"},
                        Case{"retract: {spin_rate: 200}\n", "retract.spin_rate"},
                        Case{"retract: {spin_rate: -1}\n", "retract.spin_rate"},
                        Case{"shutdown_ramp_time: 1\n", "shutdown_ramp_time"},
                        Case{"magnet: {spin_axis: [0, 0, 1]}\n", "magnet.moment_direction"},
                        Case{"workspace: {min: [0.2, 0, 0]}\n", "workspace.min"}}) {
    const std::string path = writeTemp(c.yaml);
    try {
      loadMotorDriveConfig(path);
      ADD_FAILURE() << "accepted: " << c.yaml;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(c.key), std::string::npos) << e.what();
    }
    std::remove(path.c_str());
  }
}

}  // namespace
}  // namespace rotamag::motor
