// Field planner logic without DDS: acceleration cap (seed ch.2 sec.5 (iii)), step-out guard (sec.5 (i)),
// input validation, and the calibration file.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include <iterator>
#include <gtest/gtest.h>

#include "rotamag/config/coil_config.h"
#include "rotamag/config/device_calibration.h"
#include "rotamag/planner/velocity_planner.h"

using namespace rotamag;

namespace {

// Seed ch.2 sec.4.3 swimmer: a11 = 0.42, a22 = 4.4, b11 = -3.9e-5, W = 8.7e-5 N.
DeviceCalibration seedCalibration() {
  DeviceCalibration c;
  c.device_id = "swimmer1";
  c.mobility.d11 = 1 / 0.42;
  c.mobility.d22 = 1 / 4.4;
  c.mobility.e11 = 3.9e-5 / 0.42;
  c.weight = 8.7e-5;
  c.step_out_frequency = 100.0;
  c.field_magnitude = 0.005;
  c.source = "seed";
  return c;
}

}  // namespace

TEST(VelocityPlanner, AccelerationCapLimitsEveryStepAndConverges) {
  PlannerLimits lim;
  lim.max_acceleration = 1e-4;
  VelocityPlanner p(seedCalibration(), lim);
  const Vec3 target(0.35e-3, 0, 0);
  p.setRequestedVelocity(target);
  Vec3 prev = Vec3::Zero();
  const double dt = 0.02;
  for (int i = 0; i < 400; ++i) {
    const auto& out = p.step(dt);
    ASSERT_LE((out.commanded_velocity - prev).norm(), lim.max_acceleration * dt * (1 + 1e-12));
    prev = out.commanded_velocity;
  }
  EXPECT_NEAR((prev - target).norm(), 0.0, 1e-15);
  // 0.35 mm/s at 1e-4 m/s^2 takes 3.5 s: not earlier.
  VelocityPlanner q(seedCalibration(), lim);
  q.setRequestedVelocity(target);
  for (int i = 0; i < 150; ++i) q.step(dt);  // 3.0 s
  EXPECT_NEAR(q.output().commanded_velocity.x(), 0.3e-3, 1e-9);
}

TEST(VelocityPlanner, OutputSatisfiesEq54ForTheCommandedVelocity) {
  const DeviceCalibration c = seedCalibration();
  VelocityPlanner p(c, PlannerLimits{});
  p.setRequestedVelocity(Vec3(0.1e-3, -0.05e-3, 0.08e-3));
  for (int i = 0; i < 500; ++i) p.step(0.02);
  const auto& out = p.output();
  const Vec3 v = helicalVelocity(out.axis, out.omega, c.gravity_direction, c.weight, c.mobility);
  EXPECT_LT((v - out.commanded_velocity).norm(), 1e-12);
  EXPECT_FALSE(out.step_out_limited);
}

TEST(VelocityPlanner, StepOutGuardNeverExceedsAndKeepsDirection) {
  DeviceCalibration c = seedCalibration();
  // Hover needs d11 W / e11 = 2.23 rad/s; allow 4 rad/s.
  c.step_out_frequency = 4.0;
  PlannerLimits lim;
  lim.step_out_margin = 0.95;
  lim.max_acceleration = 1.0;  // no smoothing: test the guard itself
  VelocityPlanner p(c, lim);
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0, 1);
  for (int i = 0; i < 2000; ++i) {
    const Vec3 v = Vec3(n(rng), n(rng), n(rng)).normalized() * 1.5e-3;
    p.setRequestedVelocity(v);
    const auto& out = p.step(1.0);
    ASSERT_LE(std::abs(out.omega), 0.95 * 4.0 + 1e-9);
    if (out.step_out_limited && out.commanded_velocity.norm() > 0) {
      ASSERT_GT(out.commanded_velocity.normalized().dot(v.normalized()), 1 - 1e-12);
    }
    const Vec3 back = helicalVelocity(out.axis, out.omega, c.gravity_direction, c.weight, c.mobility);
    ASSERT_LT((back - out.commanded_velocity).norm(), 1e-9 * (1 + v.norm()));
  }
  // Fast upward motion must be limited: Omega(1.5 mm/s up) = (1.5e-3 + 2.38*8.7e-5)/9.29e-5 = 18 rad/s.
  p.setRequestedVelocity(Vec3(0, 0, 1.5e-3));
  EXPECT_TRUE(p.step(1.0).step_out_limited);
}

// Issue 8: a descent ramped from hover through the free-sinking speed d11 W (0.207 mm/s for the seed swimmer)
// to twice it. The ch.2 solution's Omega >= 0 form flips x~ by 180 degrees at d11 W; the planner instead keeps
// the axis (vertical, pointing up as in hover) and lets Omega pass through zero continuously.
TEST(VelocityPlanner, DescentThroughFreeSinkingReversesSpinKeepsAxis) {
  const DeviceCalibration c = seedCalibration();
  PlannerLimits lim;
  lim.max_acceleration = 1e-5;  // slow ramp: 0.414 mm/s in 41 s
  VelocityPlanner p(c, lim);
  const double free_sinking = c.mobility.d11 * c.weight;
  p.setRequestedVelocity(Vec3(0, 0, -2 * free_sinking));
  const double dt = 0.02;
  double prev_omega = p.step(dt).omega;
  const Vec3 axis0 = p.output().axis;
  EXPECT_GT(axis0.z(), 0.999);  // hover axis: up
  bool crossed = false;
  for (int i = 0; i < 3000; ++i) {
    const auto& out = p.step(dt);
    ASSERT_GT(out.axis.dot(axis0), 1 - 1e-12) << "axis turned at step " << i;
    // dOmega/dt = (dv/dt) / e11 on the vertical: at most max_acceleration / e11.
    ASSERT_LE(std::abs(out.omega - prev_omega), lim.max_acceleration * dt / c.mobility.e11 * (1 + 1e-9));
    const Vec3 v = helicalVelocity(out.axis, out.omega, c.gravity_direction, c.weight, c.mobility);
    ASSERT_LT((v - out.commanded_velocity).norm(), 1e-15);
    crossed = crossed || (prev_omega > 0 && out.omega <= 0);
    prev_omega = out.omega;
  }
  EXPECT_TRUE(crossed);
  // At -2 d11 W: Omega = (v.x - d11 f.x) / e11 = (-2 d11 W + d11 W) / e11 = -d11 W / e11 (hover spin reversed).
  EXPECT_NEAR(p.output().omega, -free_sinking / c.mobility.e11, 1e-9);
  EXPECT_NEAR(p.output().commanded_velocity.z(), -2 * free_sinking, 1e-12);
}

// Issue 8: the non-unique point v = d22 f (broadside sinking at 19.8 um/s), approached along 200 directions
// (a Fibonacci sphere: from above, below, every side). Along the way the output always solves eq 54 for the
// commanded velocity once the axis has settled, the axis never turns faster than max_axis_rate, |Omega| stays
// bounded by the limit of the solution, and at the point itself the axis is kept (no jump to a fixed
// fallback) with the Omega that makes eq 54 exact about it.
TEST(VelocityPlanner, NonUniquePointApproachedFromEverySide) {
  const DeviceCalibration c = seedCalibration();
  PlannerLimits lim;
  lim.max_acceleration = 1e-4;
  const double dt = 0.02;
  const Vec3 f = c.weight * c.gravity_direction;
  const Vec3 point = c.mobility.d22 * f;
  const int n = 200;
  for (int k = 0; k < n; ++k) {
    const double zc = 1 - (2 * k + 1.0) / n;
    const double phi = k * kPi * (3 - std::sqrt(5.0));
    const Vec3 delta(std::sqrt(1 - zc * zc) * std::cos(phi), std::sqrt(1 - zc * zc) * std::sin(phi), zc);
    VelocityPlanner p(c, lim);
    p.setRequestedVelocity(point + 50e-6 * delta);
    for (int i = 0; i < 200; ++i) p.step(dt);  // settled 50 um/s from the point
    ASSERT_TRUE(p.output().axis_settled);
    // Limit of the solution along delta: x~ = +-delta, Omega -> -(d11 - d22)(f.delta)/e11 (sign with x~).
    const double omega_limit = std::abs((c.mobility.d11 - c.mobility.d22) * f.dot(delta)) / c.mobility.e11;
    Vec3 prev_axis = p.output().axis;
    for (int j = 50; j >= 0; --j) {
      p.setRequestedVelocity(point + (j * 1e-6) * delta);
      for (int i = 0; i < 3; ++i) {
        const auto& out = p.step(dt);
        const double turned = std::atan2(prev_axis.cross(out.axis).norm(), prev_axis.dot(out.axis));
        ASSERT_LE(turned, lim.max_axis_rate * dt * (1 + 1e-9)) << "k " << k << " j " << j;
        ASSERT_LE(std::abs(out.omega), std::max(omega_limit, 5.0) * 1.01) << "k " << k << " j " << j;
        if (out.axis_settled) {
          const Vec3 v = helicalVelocity(out.axis, out.omega, c.gravity_direction, c.weight, c.mobility);
          ASSERT_LT((v - out.commanded_velocity).norm(), 1e-12) << "k " << k << " j " << j;
        }
        prev_axis = out.axis;
      }
    }
    // At the point: the axis approached is kept (it is +-delta: the solution's direction all the way in).
    EXPECT_GT(std::abs(p.output().axis.dot(delta)), 1 - 1e-9) << "k " << k;
    for (int i = 0; i < 10; ++i) p.step(dt);
    const auto& out = p.output();
    EXPECT_TRUE(out.axis_settled);
    EXPECT_GT(std::abs(out.axis.dot(delta)), 1 - 1e-9) << "k " << k;
    const Vec3 v = helicalVelocity(out.axis, out.omega, c.gravity_direction, c.weight, c.mobility);
    EXPECT_LT((v - point).norm(), 1e-15) << "k " << k;
  }
}

// A 90 degree change of the solution's axis (hover -> horizontal flight of a weightless swimmer) is turned at
// max_axis_rate; meanwhile Omega is the least-squares best for the present axis, and once settled the output
// is the exact ch.2 solution.
TEST(VelocityPlanner, AxisTurnsAtBoundedRateWithBestOmega) {
  DeviceCalibration c = seedCalibration();
  PlannerLimits lim;
  lim.max_acceleration = 1.0;   // the request is taken at once: the axis turn is what is tested
  lim.max_axis_rate = 0.5;
  VelocityPlanner p(c, lim);
  p.setRequestedVelocity(Vec3(0, 0, 0.2e-3));
  p.step(0.02);
  const Vec3 axis0 = p.output().axis;
  p.setRequestedVelocity(Vec3(0.3e-3, 0, -c.mobility.d22 * c.weight));  // solution axis: +x (horizontal)
  const double dt = 0.02;
  int steps = 0;
  Vec3 prev = axis0;
  while (!p.output().axis_settled || steps == 0) {
    const auto& out = p.step(dt);
    ++steps;
    ASSERT_LT(steps, 1000);
    const double turned = std::atan2(prev.cross(out.axis).norm(), prev.dot(out.axis));
    ASSERT_LE(turned, lim.max_axis_rate * dt * (1 + 1e-9));
    // Least squares about the present axis: Omega +- h are both worse.
    auto residual = [&](double w) {
      return (helicalVelocity(out.axis, w, c.gravity_direction, c.weight, c.mobility) - out.requested_velocity).norm();
    };
    ASSERT_LE(residual(out.omega), residual(out.omega + 1e-3) + 1e-18);
    ASSERT_LE(residual(out.omega), residual(out.omega - 1e-3) + 1e-18);
    prev = out.axis;
  }
  // 90 degrees at 0.5 rad/s: pi/2 / 0.5 = 3.14 s = 158 steps of 20 ms.
  EXPECT_EQ(steps, static_cast<int>(std::ceil(kPi / 2 / (lim.max_axis_rate * dt) - 1e-9)));
  EXPECT_NEAR(p.output().axis.x(), 1.0, 1e-12);
  EXPECT_NEAR(p.output().omega, 0.3e-3 / c.mobility.e11, 1e-9);
}

// Closed loop (issue 8): with the device's axis localized 12 degrees off the commanded one (the swimmer still
// following x~), Omega is the least-squares best about the axis the device has, in the commanded axis'
// hemisphere (a localized -x_h gives the same Omega); the commanded axis itself is unchanged.
TEST(VelocityPlanner, OmegaAboutTheLocalizedAxis) {
  const DeviceCalibration c = seedCalibration();
  VelocityPlanner p(c, PlannerLimits{});
  const Vec3 v(0.05e-3, 0, 0.02e-3);
  p.setRequestedVelocity(v);
  for (int i = 0; i < 200; ++i) p.step(0.02);
  const Vec3 commanded_axis = p.output().axis;
  const Vec3 tilted = Eigen::AngleAxisd(12 * kPi / 180, commanded_axis.unitOrthogonal()) * commanded_axis;
  for (const double sign : {1.0, -1.0}) {
    p.setMeasuredAxis(sign * tilted);
    const auto& out = p.step(0.02);
    EXPECT_TRUE(out.omega_about_measured_axis);
    EXPECT_LT((out.axis - commanded_axis).norm(), 1e-12);
    EXPECT_NEAR(out.omega, helicalOmegaForAxis(v, tilted, c.gravity_direction, c.weight, c.mobility), 1e-12);
    auto residual = [&](double w) {
      return (helicalVelocity(tilted, w, c.gravity_direction, c.weight, c.mobility) - v).norm();
    };
    EXPECT_LE(residual(out.omega), residual(out.omega + 1e-3));
    EXPECT_LE(residual(out.omega), residual(out.omega - 1e-3));
    EXPECT_LT((out.model_velocity - helicalVelocity(tilted, out.omega, c.gravity_direction, c.weight, c.mobility)).norm(),
              1e-15);
  }
  p.clearMeasuredAxis();
  const auto& out = p.step(0.02);
  EXPECT_FALSE(out.omega_about_measured_axis);
  EXPECT_NEAR(out.omega, helicalOmegaForAxis(v, commanded_axis, c.gravity_direction, c.weight, c.mobility), 1e-12);
}

TEST(VelocityPlanner, BadRequestsAreRejectedAndChangeNothing) {
  VelocityPlanner p(seedCalibration(), PlannerLimits{});
  p.setRequestedVelocity(Vec3(0.1e-3, 0, 0));
  p.step(0.1);
  const Vec3 before = p.output().requested_velocity;
  EXPECT_THROW(p.setRequestedVelocity(Vec3(NAN, 0, 0)), std::invalid_argument);
  EXPECT_THROW(p.setRequestedVelocity(Vec3(0, 0, 1.0)), std::invalid_argument);  // 1 m/s: above max_speed
  EXPECT_EQ(p.output().requested_velocity, before);
  p.stop();
  EXPECT_FALSE(p.output().active);
}

TEST(DeviceCalibration, RoundTripAndValidation) {
  const auto dir = std::filesystem::temp_directory_path() / ("rotamag_cal_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "c.yaml").string();
  const DeviceCalibration c = seedCalibration();
  saveDeviceCalibration(c, path, "test");
  const DeviceCalibration r = loadDeviceCalibration(path);
  EXPECT_NEAR(r.mobility.d11, c.mobility.d11, 1e-9 * c.mobility.d11);
  EXPECT_NEAR(r.mobility.e11, c.mobility.e11, 1e-9 * c.mobility.e11);
  EXPECT_EQ(r.device_id, "swimmer1");

  std::ofstream(dir / "bad.yaml") << "device_id: s\nd11: 2.4\nd22: -1\ne11: 9e-5\nweight: 1e-4\nstep_out_frequency: 50\n"
                                     "field_magnitude: 0.005\n";
  try {
    loadDeviceCalibration((dir / "bad.yaml").string());
    FAIL() << "negative d22 accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("d22"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "missing.yaml") << "device_id: s\nd11: 2.4\n";
  EXPECT_THROW(loadDeviceCalibration((dir / "missing.yaml").string()), ConfigError);
  // A misspelt key is an error naming it and its line, not a silent default.
  {
    std::ifstream in(path);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(dir / "typo.yaml") << text << "max_axis_rat: 0.5\n";
  }
  try {
    loadDeviceCalibration((dir / "typo.yaml").string());
    FAIL() << "unknown key accepted";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("unknown key 'max_axis_rat'"), std::string::npos) << what;
    EXPECT_NE(what.find("typo.yaml:"), std::string::npos) << what;
  }
  std::filesystem::remove_all(dir);
}
