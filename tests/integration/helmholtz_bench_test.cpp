// Multi-process integration tests of the simulated Helmholtz bench (issue: the bench end to end, seed ch.2).
// The real service executables run on this test's DDS domain (ROTAMAG_DOMAIN_ID set per test by CMake).
// Assertions are physical outcomes with honest margins and bounded waits, never wall-clock precision.
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <thread>

#include <gtest/gtest.h>

#include "support/bench_stack.h"

using namespace rotamag;
using namespace rotamag::testing;
using namespace std::chrono_literals;

namespace {

Vec3 fromMsgAxis(const msg::PlannerStatus& st) { return Vec3(st.axis().x(), st.axis().y(), st.axis().z()); }

}  // namespace

// Seed fig.6: a steady horizontal 0.35 mm/s, with the plant's parameters equal to the planner's.
TEST(HelmholtzBench, HorizontalVelocityMatchesCommand) {
  StackOptions o{"horizontal_velocity"};
  if (const char* f = std::getenv("ROTAMAG_TEST_FIELD")) o.field_magnitude = std::atof(f);
  BenchStack s(o);
  s.waitReady();
  s.sendVelocity(Vec3::Zero());
  s.advance(5);
  const Vec3 v_cmd(0.35e-3, 0, 0);
  s.sendVelocity(v_cmd);
  s.advance(10);  // acceleration cap ramp (3.5 s at 1e-4 m/s^2) + transients
  const auto rec = s.record(15.0);
  ASSERT_GT(rec.size(), 500u) << s.logs();
  const Vec3 v = fitVelocity(rec);
  std::printf("horizontal: commanded %.4f mm/s, achieved [%.4f %.4f %.4f] mm/s, magnitude error %.2f %%, direction error %.3f deg\n",
              v_cmd.norm() * 1e3, v.x() * 1e3, v.y() * 1e3, v.z() * 1e3, (v.norm() / v_cmd.norm() - 1) * 100,
              angleBetweenDeg(v, v_cmd));
  EXPECT_NEAR(v.norm(), v_cmd.norm(), 0.02 * v_cmd.norm()) << "achieved " << v.transpose() * 1e3 << " mm/s";
  EXPECT_LT(angleBetweenDeg(v, v_cmd), 1.0) << "achieved " << v.transpose() * 1e3 << " mm/s";
}

// Hover: altitude drift < 20 um over 30 s.
TEST(HelmholtzBench, HoverHoldsAltitude) {
  BenchStack s({"hover"});
  s.waitReady();
  s.sendVelocity(Vec3::Zero());
  s.advance(6);
  const auto rec = s.record(30.0);
  ASSERT_GT(rec.size(), 1000u) << s.logs();
  double zmin = rec.front().p.z(), zmax = zmin;
  for (const auto& r : rec) {
    zmin = std::min(zmin, r.p.z());
    zmax = std::max(zmax, r.p.z());
  }
  const Vec3 v = fitVelocity(rec);
  const double span = rec.back().t - rec.front().t;
  std::printf("hover: z drift %.2f um (end - start), trend %.2f um over %.1f s, range %.2f um, lateral drift %.2f um\n",
              (rec.back().p.z() - rec.front().p.z()) * 1e6, v.z() * span * 1e6, span, (zmax - zmin) * 1e6,
              (rec.back().p - rec.front().p).head<2>().norm() * 1e6);
  EXPECT_LT(std::abs(rec.back().p.z() - rec.front().p.z()), 20e-6);
  EXPECT_LT(std::abs(v.z() * span), 20e-6);
  EXPECT_GT(rec.back().t - rec.front().t, 25.0) << "plant fell far behind real time";
}

// Seed fig.7b: 0.1 mm/s at 30 deg below horizontal goes down (and forward).
TEST(HelmholtzBench, ThirtyDegreesDownGoesDown) {
  BenchStack s({"thirty_down"});
  s.waitReady();
  s.sendVelocity(Vec3::Zero());
  s.advance(4);
  const double a = 30.0 * kPi / 180.0;
  const Vec3 v_cmd = 0.1e-3 * Vec3(std::cos(a), 0, -std::sin(a));
  s.sendVelocity(v_cmd);
  s.advance(6);
  const Vec3 v = fitVelocity(s.record(10.0));
  EXPECT_LT(v.z(), -0.5 * 0.1e-3 * std::sin(a)) << "achieved " << v.transpose() * 1e3 << " mm/s";
  EXPECT_GT(v.x(), 0.5 * 0.1e-3 * std::cos(a)) << "achieved " << v.transpose() * 1e3 << " mm/s";
  EXPECT_LT(angleBetweenDeg(v, v_cmd), 5.0);
}

// Issue 8: descents at, just below and just above the free-sinking speed d11 W (0.43 mm/s for swimmer1 in the
// planner's model), flown one after the other from hover. Across d11 W the ch.2 solution's Omega passes through
// zero; the field reverses its spin about the same axis, so the helix axis x_h stays within 5 degrees of the
// commanded x~ throughout (it used to turn over when the drive turned the rotation plane by 180 degrees), and
// each descent is flown at its commanded speed.
TEST(HelmholtzBench, DescentAroundFreeSinkingKeepsTheAxis) {
  BenchStack s({"descent_free_sinking"});
  s.waitReady();
  s.sendVelocity(Vec3::Zero());
  s.advance(4);
  const auto status0 = s.latestPlanner();
  ASSERT_TRUE(status0.has_value()) << s.logs();

  // speed v = e11 Omega - d11 W (axis up), so d11 W = e11 Omega_hover; e11 from the calibration file.
  const double w_hover = status0->omega();
  ASSERT_GT(w_hover, 0);
  const double free_sinking = s.plannerFreeSinkingSpeed();
  std::printf("descent: hover Omega %.3f rad/s, free sinking d11 W %.4f mm/s\n", w_hover, free_sinking * 1e3);
  const Vec3 up0 = fromMsgAxis(*status0);
  for (const double factor : {0.9, 1.0, 1.1}) {
    const double speed = factor * free_sinking;
    s.sendVelocity(Vec3(0, 0, -speed));
    // Ramp at the planner's acceleration cap (< 0.5 s between these speeds, 4.3 s from hover), then steady.
    double worst_deg = 0, min_up = 1, omega_min = 1e9, omega_max = -1e9;
    const double t_end = s.now() + (factor == 0.9 ? 9.0 : 6.0);
    while (s.now() < t_end) {
      s.advance(0.05);
      const auto truth = s.latestTruth();
      const auto st = s.latestPlanner();
      if (!truth || !st) continue;
      const auto& q = truth->orientation();
      const Vec3 x_h = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()) * Vec3::UnitX();
      const Vec3 axis = fromMsgAxis(*st);
      worst_deg = std::max(worst_deg, angleBetweenDeg(x_h, axis));
      min_up = std::min(min_up, x_h.dot(up0));
      omega_min = std::min(omega_min, st->omega());
      omega_max = std::max(omega_max, st->omega());
    }
    const Vec3 v = fitVelocity(s.record(3.0));
    const auto st = s.latestPlanner();
    ASSERT_TRUE(st.has_value());
    std::printf("descent %.1f x free sinking (%.4f mm/s): achieved vz %.4f mm/s, Omega %.3f..%.3f rad/s, x_h to x~ "
                "worst %.2f deg, x_h . (hover axis) >= %.4f\n",
                factor, speed * 1e3, v.z() * 1e3, omega_min, omega_max, worst_deg, min_up);
    EXPECT_LT(worst_deg, 5.0) << "factor " << factor;
    EXPECT_GT(min_up, std::cos(5.0 * kPi / 180)) << "the swimmer turned over at factor " << factor;
    EXPECT_NEAR(-v.z(), speed, 0.05 * speed) << "factor " << factor;
    // Sideways drift: the plant's 3.5-turn helix couples axial and lateral motion (A13, B31 != 0,
    // docs/physics.md) where the planner's diagonal model does not; measured ~10 % of the descent speed.
    EXPECT_LT(v.head<2>().norm(), 0.2 * speed) << "factor " << factor;
    // The commanded axis is the hover's all the way: the spin sense carries the sign (Omega < 0 above d11 W).
    EXPECT_GT(fromMsgAxis(*st).dot(up0), 1 - 1e-6) << "factor " << factor;
    if (factor > 1) EXPECT_LT(st->omega(), 0) << "factor " << factor;
    if (factor < 1) EXPECT_GT(st->omega(), 0) << "factor " << factor;
  }
}

// Killing the planner: no setpoints -> the drive's watchdog ramps every channel to zero within its timeout.
TEST(HelmholtzBench, PlannerKilledDriveRampsToZero) {
  StackOptions o{"planner_killed"};
  o.drive_watchdog_timeout = 0.5;
  BenchStack s(o);
  s.waitReady();
  s.sendVelocity(Vec3::Zero());
  ASSERT_GT(currentEnvelope(s, 3.0), 1.0) << "coils never ran\n" << s.logs();
  s.planner()->kill9();
  const double killed = s.now();
  // Bounded wait: timeout + ramp (+ generous scheduling slack when paced on 2 loaded cores).
  bool zero = false;
  while (s.now() - killed < 6.0) {
    auto c = s.latestCoils();
    if (c && maxAbsCurrent(*c) < 0.02) {
      zero = true;
      break;
    }
    s.advance(0.01);
  }
  ASSERT_TRUE(zero) << s.logs();
  const double to_zero = s.now() - killed;
  std::printf("planner killed: coils at zero %.3f s after the kill (%s time; watchdog %.1f s + ramp)\n", to_zero,
              s.simulated() ? "model" : "wall", o.drive_watchdog_timeout);
  // In model time the watchdog is exact: the last setpoint's age reaches the timeout, then the 0.05 T/s ramp
  // (8 mT in 0.16 s) and the coils' decay. The lock-step waits for the killed planner only until it is dropped.
  if (s.simulated()) {
    EXPECT_GT(to_zero, o.drive_watchdog_timeout - 0.05);
    EXPECT_LT(to_zero, o.drive_watchdog_timeout + 0.4);
  }
  // And it stays at zero.
  EXPECT_LT(currentEnvelope(s, 1.0), 0.02);
  auto d = s.latestDrive();
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->mode(), msg::DRIVE_WATCHDOG) << "drive mode should be watchdog";
}

// A NaN or absurd setpoint is rejected, reported on the health topic, and the currents do not change.
TEST(HelmholtzBench, BadSetpointRejected) {
  StackOptions o{"bad_setpoint"};
  o.start_planner = false;
  o.drive_watchdog_timeout = 3.0;
  BenchStack s(o);
  s.waitReady();
  // A valid setpoint every 20 ms for 2 s, then the envelope measured while it still streams.
  double before = 0;
  for (int k = 0; k < 150; ++k) {
    s.sendSetpoint(Vec3::UnitZ(), 10.0, 0.005);
    if (k < 100) {
      s.advance(0.02);
    } else {
      before = std::max(before, currentEnvelope(s, 0.02));
    }
  }
  ASSERT_GT(before, 1.0) << s.logs();
  const auto d0 = s.latestDrive();
  ASSERT_TRUE(d0.has_value());

  s.sendSetpoint(Vec3(NAN, 0, 1), 10.0, 0.005);  // NaN axis
  s.sendSetpoint(Vec3::UnitX(), 10.0, 1.0);      // 1 T: absurd magnitude
  s.sendSetpoint(Vec3::UnitX(), -1e4, 0.005);    // |Omega| far above max_omega (Omega is signed)
  s.sendSetpoint(Vec3::Zero(), 10.0, 0.005);     // no axis
  s.advance(0.3);
  const double after = currentEnvelope(s, 1.0);
  EXPECT_NEAR(after, before, 0.03 * before) << "current envelope changed";
  const auto d1 = s.latestDrive();
  ASSERT_TRUE(d1.has_value());
  EXPECT_GE(d1->rejected_setpoints(), d0->rejected_setpoints() + 4);
  EXPECT_NEAR(d1->axis().z(), 1.0, 1e-3) << "axis changed";
  EXPECT_NEAR(d1->magnitude(), 0.005, 1e-4) << "magnitude changed";
  bool reported = false;
  for (const auto& h : s.healthOf("coil-drive")) reported = reported || h.last_error().size() > 0;
  EXPECT_TRUE(reported) << "rejection not reported on rotamag/health";
}

// Diagnostic: the axis response of each swimmer of the family (DIAG_DEVICE), printed.
TEST(HelmholtzBench, DISABLED_AxisResponseOf) {
  StackOptions o{std::string("axis_response_") + (std::getenv("ROTAMAG_DOMAIN_ID") ? std::getenv("ROTAMAG_DOMAIN_ID") : "0")};
  o.device_file = std::getenv("DIAG_DEVICE") ? std::getenv("DIAG_DEVICE") : "devices/swimmer_measured.yaml";
  if (const char* v = std::getenv("DIAG_FIELD")) o.field_magnitude = std::atof(v);
  o.measure_axis_response = true;
  BenchStack s(o);
  s.waitReady(30.0);
  std::ifstream f(s.calibrationPath());
  std::cout << f.rdbuf() << std::endl;
}
