// The motor allocator: setpoint validation, the pose servo against an independent trapezoid profile, the spin
// slew through zero, the bounded axis turn, and the ch.5 lateral-force law (compared with spin_law directly).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "motor_rig.h"
#include "rotamag/magnet/spin_law.h"
#include "rotamag/motor_drive/motor_allocator.h"

namespace rotamag::motor {
namespace {

using test::MotorRig;
using test::setpoint;

const Vec3 kGood(0.05, -0.02, 0.12);

TEST(MotorValidation, RejectsEachBadFieldWithItsReason) {
  MotorDriveConfig cfg;
  cfg.workspace_min.z() = 0.0;  // so that a point inside the box can still be too close to the device box
  const MotorAllocator a(cfg);
  const double nan = std::nan("");
  struct Case {
    MagnetSetpoint sp;
    const char* reason;
  };
  std::vector<Case> cases = {
      {setpoint(Vec3(nan, 0, 0.1), Vec3::UnitX(), 1), "position not finite"},
      {setpoint(kGood, Vec3(1, 0, nan), 1), "rotation_axis not finite"},
      {setpoint(kGood, Vec3::UnitX(), nan), "angular_velocity not finite"},
      {setpoint(kGood, Vec3(1, 0.1, 0), 1), "not a unit vector"},
      {setpoint(kGood, Vec3::UnitX(), cfg.max_spin_rate * 1.01), "max_spin_rate"},
      {setpoint(kGood, Vec3::UnitX(), -cfg.max_spin_rate * 1.01), "max_spin_rate"},
      {setpoint(Vec3(0.2, 0, 0.1), Vec3::UnitX(), 1), "outside the workspace box"},
      {setpoint(Vec3(0, 0, 0.31), Vec3::UnitX(), 1), "outside the workspace box"},
      {setpoint(Vec3(0, 0, 0.02), Vec3::UnitX(), 1), "device's space"},
      {setpoint(kGood, Vec3::UnitX(), 1, 2), "speed_law 2 unknown"},
      // ch.5 law: a vertical axis leaves the (downward) device off the spin plane; too fast for the motor.
      {setpoint(kGood, Vec3::UnitZ(), 5, 1), "spin plane"},
      {setpoint(kGood, Vec3::UnitX(), 2 * kPi * 2.0, 1), "max_spin_acceleration"},
  };
  for (const Case& c : cases) {
    const std::string why = a.validate(c.sp);
    EXPECT_NE(why.find(c.reason), std::string::npos) << "expected '" << c.reason << "', got '" << why << "'";
  }
  EXPECT_EQ(a.validate(setpoint(kGood, Vec3::UnitX(), -cfg.max_spin_rate)), "");
  EXPECT_EQ(a.validate(setpoint(kGood, Vec3::UnitY(), 2 * kPi * 1.23, 1)), "");  // the seed's 1.23 Hz law run
  MagnetSetpoint stop = setpoint(Vec3(nan, nan, nan), Vec3::Zero(), nan);
  stop.enable = false;  // stop = retract: the pose and spin fields are not used
  EXPECT_EQ(a.validate(stop), "");
}

TEST(MotorValidation, RejectedSetpointsChangeNothingDownstream) {
  // Two drives given the same valid stream; one also gets bad setpoints in between: identical commands.
  MotorRig clean, dirty;
  const MagnetSetpoint good = setpoint(kGood, Vec3::UnitY(), 40);
  std::vector<MagnetSetpoint> bad = {setpoint(Vec3(0, 0, 0.01), Vec3::UnitY(), 40),
                                     setpoint(kGood, Vec3::UnitY(), 1e4), setpoint(kGood, Vec3(0, 2, 0), 40),
                                     setpoint(Vec3(std::nan(""), 0, 0.1), Vec3::UnitY(), 40)};
  for (int k = 0; k < 3000; ++k) {
    clean.drive.applySetpoint(good, clean.now);
    dirty.drive.applySetpoint(good, dirty.now);
    if (k > 500 && k % 7 == 0) {
      const SetpointResult r = dirty.drive.applySetpoint(bad[k % bad.size()], dirty.now);
      EXPECT_FALSE(r.accepted);
      EXPECT_FALSE(r.reason.empty());
    }
    clean.tick();
    dirty.tick();
    ASSERT_EQ(clean.cmd().position, dirty.cmd().position) << k;
    ASSERT_EQ(clean.cmd().spin_angle, dirty.cmd().spin_angle) << k;
    ASSERT_EQ(clean.cmd().spin_rate, dirty.cmd().spin_rate) << k;
    ASSERT_EQ(clean.cmd().orientation.coeffs(), dirty.cmd().orientation.coeffs()) << k;
  }
  EXPECT_GT(dirty.drive.status().rejected_setpoints, 300u);
  EXPECT_EQ(dirty.drive.mode(), DriveMode::kRunning);
}

// Rest-to-rest distance covered after time t under speed v and acceleration a (trapezoid or triangle profile),
// written independently of the servo.
double trapezoidDistance(double total, double v, double a, double t) {
  double v_peak = v, t_acc = v / a;
  if (total < v * v / a) {
    t_acc = std::sqrt(total / a);
    v_peak = a * t_acc;
  }
  const double d_acc = 0.5 * a * t_acc * t_acc;
  const double t_cruise = (total - 2 * d_acc) / v_peak;
  if (t <= t_acc) return 0.5 * a * t * t;
  if (t <= t_acc + t_cruise) return d_acc + v_peak * (t - t_acc);
  const double td = std::min(t - t_acc - t_cruise, t_acc);
  return d_acc + v_peak * t_cruise + v_peak * td - 0.5 * a * td * td;
}

double trapezoidTime(double total, double v, double a) {
  return total < v * v / a ? 2 * std::sqrt(total / a) : total / v + v / a;
}

void checkPoseMove(const Vec3& target) {
  MotorRig rig;
  const Vec3 start = rig.cfg.retract_position;
  const double v = rig.cfg.max_speed, a = rig.cfg.max_acceleration, dt = rig.dt();
  const double total = (target - start).norm();
  const Vec3 dir = (target - start) / total;
  const double t_arrive = trapezoidTime(total, v, a);
  rig.tick();  // the first tick does not advance (dt = 0)
  const double t0 = rig.now;
  Vec3 v_prev = Vec3::Zero();
  double arrived = -1, max_speed = 0, max_acc = 0, max_profile_err = 0, max_off_line = 0;
  const int n = static_cast<int>((t_arrive + 1.0) / dt);
  for (int k = 0; k < n; ++k) {
    rig.drive.applySetpoint(setpoint(target, Vec3::UnitX(), 0), rig.now);
    rig.tick();
    const Vec3 p = rig.cmd().position, vel = rig.cmd().velocity;
    const double t = rig.now - t0;
    max_speed = std::max(max_speed, vel.norm());
    max_acc = std::max(max_acc, (vel - v_prev).norm() / dt);
    v_prev = vel;
    const double s = (p - start).dot(dir);
    max_off_line = std::max(max_off_line, ((p - start) - s * dir).norm());
    max_profile_err = std::max(max_profile_err, std::abs(s - trapezoidDistance(total, v, a, t)));
    if (arrived < 0 && p == target && vel.isZero(0)) arrived = t;
  }
  EXPECT_LE(max_speed, v * (1 + 1e-12));
  EXPECT_LE(max_acc, a * (1 + 1e-9));
  EXPECT_LT(max_off_line, 1e-12);                  // a rest-to-rest move is straight
  EXPECT_LT(max_profile_err, 2e-4) << total;       // within the discretisation of the time-optimal profile
  ASSERT_GT(arrived, 0) << "never came to rest on the target";
  EXPECT_NEAR(arrived, t_arrive, 0.01) << total;   // the time-optimal time under both limits
  EXPECT_EQ(rig.drive.status().hard_clamps, 0u);
  EXPECT_EQ(rig.drive.status().workspace_guards, 0u);
}

TEST(MotorPoseServo, LongMoveFollowsTheTrapezoidUnderSpeedAndAccelerationLimits) {
  checkPoseMove(Vec3(0.1, 0.05, 0.1));
}

TEST(MotorPoseServo, ShortMoveFollowsTheTriangleProfile) { checkPoseMove(Vec3(0.004, 0.0, 0.275)); }

TEST(MotorPoseServo, RetargetingMidMoveKeepsTheLimits) {
  MotorRig rig;
  Vec3 v_prev = Vec3::Zero();
  double max_speed = 0, max_acc = 0;
  for (int k = 0; k < 8000; ++k) {
    const Vec3 target = (k / 700) % 2 ? Vec3(-0.12, 0.1, 0.08) : Vec3(0.12, -0.1, 0.2);
    rig.drive.applySetpoint(setpoint(target, Vec3::UnitX(), 0), rig.now);
    rig.tick();
    const Vec3 vel = rig.cmd().velocity;
    max_speed = std::max(max_speed, vel.norm());
    if (k > 0) max_acc = std::max(max_acc, (vel - v_prev).norm() / rig.dt());
    v_prev = vel;
  }
  EXPECT_LE(max_speed, rig.cfg.max_speed * (1 + 1e-12));
  EXPECT_LE(max_acc, rig.cfg.max_acceleration * (1 + 1e-9));
  EXPECT_EQ(rig.drive.status().hard_clamps, 0u);
}

TEST(MotorSpin, ReversesThroughZeroWithoutAJumpInAngleOrRate) {
  MotorRig rig;
  const Vec3 axis = Vec3::UnitY();
  rig.stream(setpoint(kGood, axis, 60), 3000);  // axis turned, spinning at +60 rad/s
  ASSERT_DOUBLE_EQ(rig.cmd().spin_rate, 60);
  const Quat q_before = rig.cmd().orientation;
  const double alpha = rig.cfg.max_spin_acceleration, dt = rig.dt();
  double prev_angle = rig.cmd().spin_angle, prev_rate = rig.cmd().spin_rate;
  bool crossed = false;
  int ticks_to_reverse = -1;
  for (int k = 0; k < 1000; ++k) {
    rig.drive.applySetpoint(setpoint(kGood, axis, -60), rig.now);
    rig.tick();
    const double angle = rig.cmd().spin_angle, rate = rig.cmd().spin_rate;
    EXPECT_LE(std::abs(rate - prev_rate), alpha * dt * (1 + 1e-12)) << k;
    EXPECT_LE(rate, prev_rate) << k;  // monotonic: no bounce
    EXPECT_NEAR(angle - prev_angle, rate * dt, 1e-12) << k;  // the angle integrates the rate: continuous
    if (prev_rate > 0 && rate <= 0) crossed = true;
    if (ticks_to_reverse < 0 && rate == -60) ticks_to_reverse = k + 1;
    prev_angle = angle;
    prev_rate = rate;
    // No flip: the holder (and so the rotation axis) does not move while the spin reverses.
    ASSERT_LT((rig.cmd().orientation.coeffs() - q_before.coeffs()).norm(), 1e-15);
  }
  EXPECT_TRUE(crossed);
  EXPECT_NEAR(ticks_to_reverse * dt, 120.0 / alpha, 2 * dt);  // 120 rad/s at alpha
}

TEST(MotorAxis, TurnsAtTheBoundedRateAndTheHolderSpinsAboutIt) {
  MotorRig rig;
  const Vec3 target = Vec3(0, 1, 1).normalized();
  const double rate = rig.cfg.max_axis_rate, dt = rig.dt();
  const double angle = std::acos(Vec3::UnitX().dot(target));  // from the initial axis x
  Vec3 prev = rig.drive.allocator().rotationAxis();
  int done = -1;
  for (int k = 0; k < 3000; ++k) {
    rig.drive.applySetpoint(setpoint(rig.cfg.retract_position, target, 10), rig.now);
    rig.tick();
    const Vec3 axis = rig.cmd().orientation * rig.cfg.holder_spin_axis;  // what the port was told
    EXPECT_LE(std::atan2(axis.cross(prev).norm(), axis.dot(prev)), rate * dt * (1 + 1e-9) + 1e-12) << k;
    prev = axis;
    if (done < 0 && (axis - target).norm() < 1e-12) done = k;
  }
  ASSERT_GT(done, 0);
  EXPECT_NEAR(done * dt, angle / rate, 2 * dt);
  EXPECT_EQ(rig.drive.status().hard_clamps, 0u);
}

TEST(MotorSpeedLaw, FollowsTheCh5AngleProfile) {
  MotorRig rig;
  const double mean_rate = 2 * kPi * 1.23;  // the seed's run (ch.5 fig.4c, K_hat ~ 3)
  const double k_hat = lawGainForMeanRate(mean_rate);
  EXPECT_NEAR(magnet::spinLawMeanFrequency(k_hat), 1.23, 1e-12);
  const Vec3 axis = Vec3::UnitY();
  rig.stream(setpoint(kGood, axis, mean_rate, 1), 4000);  // axis turned (x -> y), rate locked onto the law
  const MotorAllocator& alloc = rig.drive.allocator();
  ASSERT_LT((alloc.rotationAxis() - axis).norm(), 1e-12);

  // Reference: eq 3 integrated by RK4 at a tenth of the loop period from the drive's present theta.
  double theta_ref = alloc.lawAngle();
  const double dt = rig.dt(), h = dt / 10;
  const double period = magnet::spinLawPeriod(k_hat);
  const Vec3 d_perp = Vec3(0, 0, -1);  // the device direction (below) is already in the spin plane (axis y)
  const Vec3 m_l = rig.cfg.holder_moment_direction.normalized();
  double max_angle_err = 0, max_rate_err = 0, max_geom_err = 0;
  double prev_theta = alloc.lawAngle();
  std::vector<double> crossings;
  const int n = static_cast<int>(2.2 * period / dt);
  for (int k = 0; k < n; ++k) {
    rig.drive.applySetpoint(setpoint(kGood, axis, mean_rate, 1), rig.now);
    rig.tick();
    for (int j = 0; j < 10; ++j) {
      auto f = [&](double th) { return magnet::spinLawRate(k_hat, th); };
      const double k1 = f(theta_ref), k2 = f(theta_ref + 0.5 * h * k1), k3 = f(theta_ref + 0.5 * h * k2),
                   k4 = f(theta_ref + h * k3);
      theta_ref += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    const double theta = alloc.lawAngle();
    max_angle_err = std::max(max_angle_err, std::abs(theta - theta_ref));
    max_rate_err = std::max(max_rate_err, std::abs(rig.cmd().spin_rate - magnet::spinLawRate(k_hat, theta)));
    // theta is the dipole's angle from the device direction: check it on the commanded pose itself.
    const Vec3 m = rig.cmd().orientation * (Eigen::AngleAxisd(rig.cmd().spin_angle, rig.cfg.holder_spin_axis) * m_l);
    max_geom_err = std::max(max_geom_err, std::abs(m.dot(d_perp) - std::cos(theta)));
    if (std::floor(theta / (2 * kPi)) != std::floor(prev_theta / (2 * kPi))) crossings.push_back(rig.now);
    prev_theta = theta;
  }
  EXPECT_LT(max_angle_err, 2e-3);                          // [rad] over two revolutions
  EXPECT_LT(max_rate_err, 0.01 * lawPeakRate(k_hat));      // the midpoint rate vs eq 3 at the end point
  EXPECT_LT(max_geom_err, 1e-9);
  ASSERT_GE(crossings.size(), 2u);
  EXPECT_NEAR(crossings[1] - crossings[0], period, 2 * dt);  // one revolution takes the law's period
  EXPECT_EQ(rig.drive.status().hard_clamps, 0u);
}

TEST(MotorSpeedLaw, PeakFiguresMatchTheLaw) {
  const double k = 2.5;
  double peak_rate = 0, peak_acc = 0;
  for (int i = 0; i <= 200000; ++i) {
    const double th = 2 * kPi * i / 200000.0, e = 1e-6;
    peak_rate = std::max(peak_rate, magnet::spinLawRate(k, th));
    // theta'' = f'(theta) f(theta), by a central difference of eq 3
    const double fp = (magnet::spinLawRate(k, th + e) - magnet::spinLawRate(k, th - e)) / (2 * e);
    peak_acc = std::max(peak_acc, std::abs(fp * magnet::spinLawRate(k, th)));
  }
  EXPECT_NEAR(lawPeakRate(k), peak_rate, 1e-9);
  EXPECT_NEAR(lawPeakAcceleration(k), peak_acc, 1e-4 * peak_acc);
}

TEST(MotorSpeedLaw, NegativeRateRunsTheLawBackwards) {
  MotorRig rig;
  const double mean_rate = -2 * kPi * 0.8;
  const double k_hat = lawGainForMeanRate(mean_rate);
  rig.stream(setpoint(kGood, Vec3::UnitY(), mean_rate, 1), 4000);
  EXPECT_EQ(rig.drive.status().speed_law, SpeedLaw::kLateralForce);
  const MotorAllocator& alloc = rig.drive.allocator();
  const double start = alloc.spinAngle();
  double max_rate_err = 0;
  for (int k = 0; k < 2000; ++k) {
    rig.drive.applySetpoint(setpoint(kGood, Vec3::UnitY(), mean_rate, 1), rig.now);
    rig.tick();
    ASSERT_LT(rig.cmd().spin_rate, 0) << k;
    max_rate_err = std::max(max_rate_err, std::abs(-rig.cmd().spin_rate - magnet::spinLawRate(k_hat, alloc.lawAngle())));
  }
  EXPECT_LT(max_rate_err, 0.01 * lawPeakRate(k_hat));
  // Two seconds at the law's mean frequency (the angle over whole periods would be exact; here within a turn).
  EXPECT_NEAR((alloc.spinAngle() - start) / (2.0 * 2 * kPi), mean_rate / (2 * kPi), 0.5 / 2.0);
}

TEST(MotorWorkspace, GuardKeepsTheMagnetOutOfTheDeviceSpace) {
  // A box that reaches down beside the device box: the straight path between two admissible points low on
  // either side passes over the device box closer than min_clearance. The guard slides it over instead.
  MotorDriveConfig cfg;
  cfg.workspace_min.z() = 0.0;
  MotorRig rig(cfg);
  const Vec3 a(-0.14, 0, 0.03), b(0.14, 0, 0.03);
  ASSERT_EQ(rig.drive.allocator().validate(setpoint(a, Vec3::UnitX(), 0)), "");
  ASSERT_EQ(rig.drive.allocator().validate(setpoint(b, Vec3::UnitX(), 0)), "");
  ASSERT_NE(rig.drive.allocator().validate(setpoint(Vec3(0, 0, 0.03), Vec3::UnitX(), 0)), "");
  double min_clearance = 1;
  bool at_b = false;
  for (int k = 0; k < 30000 && !at_b; ++k) {
    rig.drive.applySetpoint(setpoint(k < 10000 ? a : b, Vec3::UnitX(), 0), rig.now);
    rig.tick();
    min_clearance = std::min(min_clearance, deviceClearance(cfg, rig.cmd().position));
    at_b = k > 10000 && rig.cmd().position == b;
  }
  EXPECT_GE(min_clearance, cfg.min_clearance - 1e-12);
  EXPECT_TRUE(at_b);
  EXPECT_GT(rig.drive.status().workspace_guards, 0u);
}

}  // namespace
}  // namespace rotamag::motor
