// The canopen motor port (canopen_motor_port.h) under the real motor drive and drive core: enabling, spin
// velocity and the measured angle, a fault reported as the core's fault with no output until the operator's
// re-arm (the explicit reset), the quick-stop frames of a disabled drive, the arm's fault; the motor_drive.yaml
// keys of the port; the SocketCAN transport's error on a missing interface (and vcan0 when present).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <unistd.h>

#include "cia402_fake_drive.h"
#include "rotamag/config/coil_config.h"  // ConfigError
#include "rotamag/motor_drive/canopen_motor_port.h"
#include "rotamag/motor_drive/motor_config.h"
#include "rotamag/motor_drive/motor_drive.h"
#include "rotamag/motor_drive/socketcan_transport.h"

namespace rotamag::motor {
namespace {

using test::FakeCia402Drive;
using test::ManualClock;

// An arm that reaches every commanded pose one cycle later, with an injectable protective stop.
class FakeRobotArm : public RobotArm {
 public:
  void commandPose(const Vec3& p, const Quat& q, const Vec3&, bool) override {
    ++commands;
    if (fault_) return;  // a stopped arm holds
    measured_p = p;
    measured_q = q;
    fresh_ = true;
  }
  bool readPose(Vec3& p, Quat& q) override {
    if (!fresh_) return false;
    p = measured_p;
    q = measured_q;
    fresh_ = false;
    return true;
  }
  bool faulted() const override { return fault_; }
  std::string faultReason() const override { return fault_ ? "protective stop" : ""; }
  void resetFault() override {
    fault_ = false;
    ++resets;
  }
  std::string name() const override { return "fake arm"; }
  void protectiveStop() { fault_ = true; }

  Vec3 measured_p = Vec3::Zero();
  Quat measured_q = Quat::Identity();
  int commands = 0;
  int resets = 0;

 private:
  bool fault_ = false;
  bool fresh_ = false;
};

MotorDriveConfig canopenConfig() {
  MotorDriveConfig c;
  c.port = "canopen";
  return c;
}

struct PortRig {
  PortRig()
      : cfg(canopenConfig()), bus(cfg.canopen.node_id, clock),
        port(cfg.canopen, bus, arm, cfg.retract_position, [this] { return clock.t; }), drive(cfg, port) {}
  double dt() const { return 1.0 / cfg.rate_hz; }
  void tick(int n = 1) {
    for (int i = 0; i < n; ++i) {
      clock.t += dt();
      drive.tick(clock.t);
      drive.takeEvents(events);
      for (const auto& e : events)
        if (e.kind == DriveEvent::Kind::kFault) last_fault = e.message;
    }
  }
  void stream(const MagnetSetpoint& sp, int n) {
    for (int i = 0; i < n; ++i) {
      drive.applySetpoint(sp, clock.t);
      tick();
    }
  }
  MotorDriveConfig cfg;
  ManualClock clock;
  FakeCia402Drive bus;
  FakeRobotArm arm;
  CanopenMotorPort port;
  MotorDrive drive;
  std::vector<DriveEvent> events;
  std::string last_fault;
};

MagnetSetpoint spinAt(double omega) {
  MagnetSetpoint sp;
  sp.device_id = "capsule";
  sp.position = Vec3(0.0, 0.0, 0.2);
  sp.rotation_axis = Vec3::UnitX();
  sp.angular_velocity = omega;
  return sp;
}

TEST(CanopenPort, DriveEnablesTheAxisAndSpinsAtTheCommandedRate) {
  PortRig rig;
  EXPECT_TRUE(rig.drive.measures());
  rig.stream(spinAt(20.0), 3000);
  ASSERT_EQ(rig.drive.mode(), DriveMode::kRunning) << rig.last_fault;
  EXPECT_EQ(rig.port.axis().state(), Cia402Axis::AxisState::kEnabled);
  EXPECT_EQ(rig.bus.rpdos().back().target_velocity, rig.port.axis().rateToVelocityUnits(20.0));
  // The core's measurement is the encoder's: angle from the fake's position, rate from its velocity.
  const drive::Measurement& m = rig.drive.core().status().measured;
  ASSERT_TRUE(m.valid);
  // The last read answered the SYNC before the latest one: one tick (20 rad/s * 1 ms) behind the fake's position.
  const double count = 2 * M_PI / rig.cfg.canopen.counts_per_rev;
  EXPECT_NEAR(m.value[kOutSpin],
              rig.port.axis().countsToAngle(static_cast<double>(rig.bus.position())) - 20.0 * rig.dt(), 2 * count);
  EXPECT_NEAR(m.rate[kOutSpin], 20.0, 2 * M_PI / 16384);
  // The measured angle advances like the commanded one (velocity mode: same increments, up to the latency).
  const double cmd0 = rig.drive.status().spin_angle, meas0 = m.value[kOutSpin];
  rig.stream(spinAt(20.0), 1000);
  const drive::Measurement& m1 = rig.drive.core().status().measured;
  EXPECT_NEAR(m1.value[kOutSpin] - meas0, rig.drive.status().spin_angle - cmd0, 2 * 20.0 * rig.dt());
  // The arm got the pose: the measured position is the command.
  EXPECT_NEAR((Vec3(m1.value[0], m1.value[1], m1.value[2]) - rig.drive.status().position).norm(), 0, 1e-12);
}

TEST(CanopenPort, DriveFaultBecomesCoreFaultAndNeedsTheOperatorsReArm) {
  PortRig rig;
  rig.stream(spinAt(20.0), 3000);
  ASSERT_EQ(rig.drive.mode(), DriveMode::kRunning);
  rig.bus.injectFault(0x3210);  // DC-link over-voltage
  rig.stream(spinAt(20.0), 3);
  ASSERT_EQ(rig.drive.mode(), DriveMode::kFault);
  EXPECT_NE(rig.last_fault.find("0x3210"), std::string::npos) << rig.last_fault;
  EXPECT_TRUE(rig.port.faultReported());
  // Setpoints keep coming; nothing but quick stop / zero goes out, for seconds.
  rig.bus.clearLogs();
  rig.stream(spinAt(20.0), 2000);
  EXPECT_EQ(rig.drive.mode(), DriveMode::kFault);
  for (const auto& r : rig.bus.rpdos()) {
    ASSERT_EQ(r.controlword, cw::kQuickStop);
    ASSERT_EQ(r.target_velocity, 0);
  }
  EXPECT_EQ(rig.bus.state(), Cia402State::kFault);
  // The operator re-arms (DriveControl enable): the port resets the axis (bit 7 edge) and it runs again.
  rig.drive.applyControl(true, "operator reset", rig.clock.t);
  rig.stream(spinAt(20.0), 3000);
  EXPECT_EQ(rig.drive.mode(), DriveMode::kRunning) << rig.last_fault;
  EXPECT_EQ(rig.port.axis().state(), Cia402Axis::AxisState::kEnabled);
  EXPECT_EQ(rig.bus.rpdos().back().target_velocity, rig.port.axis().rateToVelocityUnits(20.0));
  EXPECT_EQ(rig.port.axis().faults(), 1u);
}

TEST(CanopenPort, FollowingErrorThroughTheDriveIsAFault) {
  PortRig rig;
  rig.stream(spinAt(20.0), 3000);
  ASSERT_EQ(rig.drive.mode(), DriveMode::kRunning);
  rig.bus.setStalled(true);
  const double t0 = rig.clock.t;
  while (rig.drive.mode() != DriveMode::kFault && rig.clock.t - t0 < 1.0) rig.stream(spinAt(20.0), 1);
  ASSERT_EQ(rig.drive.mode(), DriveMode::kFault);
  const auto& a = rig.cfg.canopen;
  EXPECT_NEAR(rig.clock.t - t0, a.following_error_window / 20.0 + a.following_error_time, 3 * rig.dt());
  EXPECT_NE(rig.last_fault.find("following error"), std::string::npos) << rig.last_fault;
}

TEST(CanopenPort, FeedbackTimeoutThroughTheDriveIsAFault) {
  PortRig rig;
  rig.stream(spinAt(5.0), 3000);
  ASSERT_EQ(rig.drive.mode(), DriveMode::kRunning);
  rig.bus.setMuteTpdo(true);
  rig.stream(spinAt(5.0), 100);
  ASSERT_EQ(rig.drive.mode(), DriveMode::kFault);
  EXPECT_NE(rig.last_fault.find("feedback timeout"), std::string::npos) << rig.last_fault;
}

TEST(CanopenPort, DisabledDriveSendsQuickStopAndZeroVelocityEveryTick) {
  PortRig rig;
  rig.stream(spinAt(30.0), 3000);
  ASSERT_EQ(rig.drive.mode(), DriveMode::kRunning);
  rig.drive.applyControl(false, "operator", rig.clock.t);
  rig.tick(8000);  // the allocator spins down and retracts within its limits, then the core writes zero()
  ASSERT_EQ(rig.drive.mode(), DriveMode::kDisabled);
  ASSERT_TRUE(rig.drive.allocator().atZero());
  rig.bus.clearLogs();
  rig.tick(100);
  ASSERT_EQ(rig.bus.rpdos().size(), 100u);  // every tick, not silence
  for (const auto& r : rig.bus.rpdos()) {
    EXPECT_EQ(r.controlword, cw::kQuickStop);
    EXPECT_EQ(r.target_velocity, 0);
  }
  EXPECT_EQ(rig.bus.state(), Cia402State::kSwitchOnDisabled);
  EXPECT_EQ(rig.bus.velocity(), 0);
  EXPECT_EQ(rig.arm.measured_p, rig.cfg.retract_position);  // the arm took the retract point
}

TEST(CanopenPort, ArmProtectiveStopFaultsAndIsResetOnReArm) {
  PortRig rig;
  rig.stream(spinAt(10.0), 3000);
  ASSERT_EQ(rig.drive.mode(), DriveMode::kRunning);
  rig.arm.protectiveStop();
  rig.stream(spinAt(10.0), 2);
  ASSERT_EQ(rig.drive.mode(), DriveMode::kFault);
  EXPECT_NE(rig.last_fault.find("protective stop"), std::string::npos) << rig.last_fault;
  rig.stream(spinAt(10.0), 100);
  EXPECT_EQ(rig.bus.rpdos().back().target_velocity, 0);  // the spin stops too
  EXPECT_EQ(rig.arm.resets, 0);
  rig.drive.applyControl(true, "operator reset", rig.clock.t);
  rig.stream(spinAt(10.0), 3000);
  EXPECT_EQ(rig.arm.resets, 1);
  EXPECT_EQ(rig.drive.mode(), DriveMode::kRunning) << rig.last_fault;
}

// --- configuration

std::string writeYaml(const std::string& text) {
  char path[] = "/tmp/rotamag_canopen_XXXXXX.yaml";
  const int fd = mkstemps(path, 5);
  EXPECT_GE(fd, 0);
  close(fd);
  std::ofstream(path) << text;
  return path;
}

std::string loadError(const std::string& text) {
  const std::string path = writeYaml(text);
  std::string what;
  try {
    loadMotorDriveConfig(path);
  } catch (const ConfigError& e) {
    what = e.what();
  }
  std::remove(path.c_str());
  return what;
}

TEST(CanopenPort, ConfigReadsTheCanopenSection) {
  const std::string path = writeYaml(
      "port: canopen\n"
      "canopen:\n"
      "  interface: can1\n  node_id: 5\n  mode: pv\n  configure_pdos: false\n  encoder_counts_per_rev: 4096\n"
      "  encoder_offset: -12\n  velocity_units_per_count: 10\n  following_error_window: 0.3\n"
      "  following_error_time: 0.02\n  feedback_timeout: 0.01\n  heartbeat_period: 0.05\n"
      "  heartbeat_timeout: 0.2\n  enable_timeout: 2\n  sdo_timeout: 0.1\n  quick_stop_deceleration: 2000\n"
      "  profile_acceleration: 600\n  arm: none\n");
  const MotorDriveConfig c = loadMotorDriveConfig(path);
  std::remove(path.c_str());
  EXPECT_EQ(c.port, "canopen");
  EXPECT_EQ(c.can_interface, "can1");
  EXPECT_EQ(c.canopen.node_id, 5);
  EXPECT_EQ(c.canopen.mode, kModeProfileVelocity);
  EXPECT_FALSE(c.canopen.configure_pdos);
  EXPECT_EQ(c.canopen.counts_per_rev, 4096);
  EXPECT_EQ(c.canopen.encoder_offset, -12);
  EXPECT_EQ(c.canopen.velocity_units_per_count, 10);
  EXPECT_EQ(c.canopen.following_error_window, 0.3);
  EXPECT_EQ(c.canopen.following_error_time, 0.02);
  EXPECT_EQ(c.canopen.feedback_timeout, 0.01);
  EXPECT_EQ(c.canopen.heartbeat_period, 0.05);
  EXPECT_EQ(c.canopen.heartbeat_timeout, 0.2);
  EXPECT_EQ(c.canopen.enable_timeout, 2);
  EXPECT_EQ(c.canopen.sdo_timeout, 0.1);
  EXPECT_EQ(c.canopen.quick_stop_deceleration, 2000);
  EXPECT_EQ(c.canopen.profile_acceleration, 600);
  EXPECT_EQ(c.arm, "none");
}

TEST(CanopenPort, ConfigErrorsNameTheKey) {
  EXPECT_NE(loadError("port: can\n").find("port"), std::string::npos);
  EXPECT_NE(loadError("port: canopen\ncanopen: {bitrate: 1000000}\n").find("bitrate"), std::string::npos);
  EXPECT_NE(loadError("port: canopen\ncanopen: {node_id: 0}\n").find("node_id"), std::string::npos);
  EXPECT_NE(loadError("port: canopen\ncanopen: {mode: csp}\n").find("canopen.mode"), std::string::npos);
  EXPECT_NE(loadError("port: canopen\ncanopen: {arm: ur5}\n").find("canopen.arm"), std::string::npos);
  EXPECT_NE(loadError("port: canopen\ncanopen: {interface: ''}\n").find("canopen.interface"), std::string::npos);
  EXPECT_NE(loadError("port: canopen\ncanopen: {feedback_timeout: 0.001}\n").find("canopen.feedback_timeout"),
            std::string::npos);
  EXPECT_NE(loadError("port: canopen\ncanopen: {heartbeat_timeout: 0.05}\n").find("canopen.heartbeat_timeout"),
            std::string::npos);
  EXPECT_NE(loadError("port: canopen\ncanopen: {quick_stop_deceleration: 100}\n").find("canopen.quick_stop_deceleration"),
            std::string::npos);
  EXPECT_NE(loadError("port: canopen\ncanopen: {mode: pv, profile_acceleration: 100}\n").find("canopen.profile_acceleration"),
            std::string::npos);
  EXPECT_EQ(loadError("port: canopen\n"), "");  // defaults are valid
}

TEST(CanopenPort, DeployedConfigStillLoads) {
  const MotorDriveConfig c = loadMotorDriveConfig(std::string(ROTAMAG_SOURCE_DIR) + "/deploy/config/motor_drive.yaml");
  EXPECT_EQ(c.port, "sim");
  EXPECT_EQ(c.can_interface, "can0");
}

// --- SocketCAN

TEST(SocketCan, MissingInterfaceIsAClearError) {
  try {
    SocketCanTransport t("rmcan_nonexist");
    FAIL() << "opened a nonexistent interface";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no CAN interface 'rmcan_nonexist'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(SocketCanTransport(""), std::runtime_error);
  EXPECT_THROW(SocketCanTransport("a_name_longer_than_15"), std::runtime_error);
}

TEST(SocketCan, FramesCrossVcan0WhenPresent) {
  std::unique_ptr<SocketCanTransport> a, b;
  try {
    a = std::make_unique<SocketCanTransport>("vcan0");
    b = std::make_unique<SocketCanTransport>("vcan0");
  } catch (const std::runtime_error& e) {
    GTEST_SKIP() << "no vcan0 (ip link add dev vcan0 type vcan; ip link set vcan0 up): " << e.what();
  }
  CanFrame f;
  f.id = cob::kRpdo1 + 3;
  f.len = 7;
  putU16(f, 0, cw::kEnableOperation);
  f.data[2] = kModeCyclicSynchronousVelocity;
  putI32(f, 3, -123456);
  a->send(f);
  CanFrame g;
  ASSERT_TRUE(b->receive(g, 0.5));
  EXPECT_EQ(g.id, f.id);
  EXPECT_EQ(g.len, 7);
  EXPECT_EQ(getU16(g, 0), cw::kEnableOperation);
  EXPECT_EQ(getI32(g, 3), -123456);
  EXPECT_FALSE(b->receive(g, 0.01));  // nothing else on the bus
}

}  // namespace
}  // namespace rotamag::motor
