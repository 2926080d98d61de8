// RotatingFieldSynthesizer: phase continuity, rate limits, geometry invariants, steady rotation against the
// closed form B(t) = b (u cos(Omega t) + w sin(Omega t)) (idl/coil.idl, seed ch.2 sec.3), ramp to zero.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "rotamag/control/rotating_field.h"

namespace rotamag {
namespace {

Vec3 randomUnit(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Vec3 v(n(rng), n(rng), n(rng));
  return v.normalized();
}

double angleBetween(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

void expectGeometry(const RotatingFieldSynthesizer& s) {
  EXPECT_NEAR(s.axis().norm(), 1.0, 1e-12);
  EXPECT_NEAR(s.direction().norm(), 1.0, 1e-12);
  EXPECT_NEAR(s.direction().dot(s.axis()), 0.0, 1e-12);
}

RotatingFieldLimits testLimits() {
  RotatingFieldLimits l;
  l.max_axis_rate = kPi / 2;
  l.max_omega_accel = 400;
  l.max_magnitude_rate = 0.05;
  l.ramp_down_rate = 0.08;
  l.max_phase_rate = kPi;
  return l;
}

// Random targets, phase references and ramps: the field never moves more per step than its rates allow,
// the axis never turns faster than max_axis_rate, and e stays a unit vector normal to the axis.
TEST(RotatingField, PhaseContinuousUnderRandomTargets) {
  const RotatingFieldLimits lim = testLimits();
  RotatingFieldSynthesizer s(lim);
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const double dt = 1e-3;
  double max_ratio = 0;
  int steps_with_turns = 0;
  for (int k = 0; k < 60000; ++k) {
    if (k % 250 == 0) {
      const double r = uni(rng);
      if (r < 0.1) {
        s.rampToZero();
      } else {
        s.setTarget(randomUnit(rng), 200 * uni(rng), 0.012 * uni(rng));
        if (r > 0.7) {
          EXPECT_TRUE(s.setPhaseReference(randomUnit(rng)));
        }
      }
    }
    if (k % 4000 == 1) s.setTarget(-s.axis(), s.targetOmega(), s.targetMagnitude());  // antiparallel flip
    const Vec3 b0 = s.field();
    const Vec3 a0 = s.axis();
    const double m0 = s.magnitude();
    const double w0 = s.omega();
    s.step(dt);
    const double m = std::max(m0, s.magnitude());
    const double w = std::max(std::abs(w0), std::abs(s.omega()));
    const double mag_rate = std::max(lim.max_magnitude_rate, lim.ramp_down_rate);
    const double bound = (m * (w + lim.max_axis_rate + lim.max_phase_rate) + mag_rate) * dt;
    const double jump = (s.field() - b0).norm();
    ASSERT_LE(jump, bound * (1 + 1e-9) + 1e-15) << "step " << k;
    max_ratio = std::max(max_ratio, jump / bound);
    const double turned = angleBetween(a0, s.axis());
    ASSERT_LE(turned, lim.max_axis_rate * dt * (1 + 1e-9)) << "step " << k;
    if (turned > 0) ++steps_with_turns;
    ASSERT_NEAR(s.direction().dot(s.axis()), 0.0, 1e-12);
    ASSERT_NEAR(s.direction().norm(), 1.0, 1e-12);
    ASSERT_NEAR(s.field().norm(), s.magnitude(), 1e-15);
  }
  // The test exercised the limits (not a vacuous pass).
  EXPECT_GT(max_ratio, 0.5);
  EXPECT_GT(steps_with_turns, 5000);
}

// Issue 8: a reversal of the spin sense ((z, +Omega) -> (-z, +Omega), the same as (z, -Omega)) slews Omega
// through zero about the same axis: the rotation plane never turns, B and dB/dt are continuous (their changes
// per step bounded by the slew rates), and the phase is the integral of the signed Omega.
TEST(RotatingField, SpinReversalSlewsThroughZeroWithThePlaneKept) {
  const RotatingFieldLimits lim = testLimits();  // max_omega_accel 400 rad/s^2
  const double dt = 1e-3, b = 0.008, omega = 12.0;
  for (const bool as_negative_omega : {false, true}) {
    RotatingFieldSynthesizer s(lim);
    s.reset(Vec3::UnitZ(), Vec3::UnitX());
    s.setTarget(Vec3::UnitZ(), omega, b);
    for (int k = 0; k < 1000; ++k) s.step(dt);
    ASSERT_DOUBLE_EQ(s.omega(), omega);
    if (as_negative_omega) {
      s.setTarget(Vec3::UnitZ(), -omega, b);
    } else {
      s.setTarget(-Vec3::UnitZ(), omega, b);  // flipped to (z, -omega): nearer the present axis
    }
    EXPECT_EQ(s.targetAxis(), Vec3::UnitZ());
    EXPECT_DOUBLE_EQ(s.targetOmega(), -omega);
    double phase = s.phase();
    Vec3 e = s.direction();
    Vec3 b_prev = s.field(), rate_prev = s.fieldRate();
    double w_prev = s.omega();
    bool crossed = false;
    for (int k = 0; k < 200; ++k) {
      s.step(dt);
      ASSERT_EQ(s.axis(), Vec3::UnitZ()) << "the plane turned at step " << k;
      ASSERT_LE(std::abs(s.omega() - w_prev), lim.max_omega_accel * dt * (1 + 1e-12));
      // Phase: trapezoidal integral of the signed Omega, e rotated by it about the fixed axis.
      const double dphi = 0.5 * (w_prev + s.omega()) * dt;
      phase += dphi;
      e = Eigen::AngleAxisd(dphi, Vec3::UnitZ()) * e;
      ASSERT_NEAR((s.direction() - e).norm(), 0.0, 1e-12);
      // Continuity: |dB| <= b |Omega| dt, |d(dB/dt)| <= b (alpha + Omega^2) dt.
      const double w = std::max(std::abs(w_prev), std::abs(s.omega()));
      ASSERT_LE((s.field() - b_prev).norm(), b * w * dt * (1 + 1e-9));
      ASSERT_LE((s.fieldRate() - rate_prev).norm(), b * (lim.max_omega_accel + w * w) * dt * (1 + 1e-6));
      crossed = crossed || (w_prev > 0 && s.omega() <= 0);
      b_prev = s.field();
      rate_prev = s.fieldRate();
      w_prev = s.omega();
    }
    EXPECT_TRUE(crossed);
    EXPECT_DOUBLE_EQ(s.omega(), -omega);  // 24 rad/s at 400 rad/s^2: 60 ms
    EXPECT_NEAR(s.fieldRate().dot(Vec3::UnitZ().cross(s.field())), -omega * b * b, 1e-12);  // spins backwards
  }
}

// Axis hold (issue 8): below hold_below_omega the field swings in its plane with amplitude
// a = A (1 - |Omega| / hold_below_omega) at f; the axis never moves, the mean rotation over whole swing periods
// is Omega's, dB/dt stays within the bound the allocator budgets (rotationRateBound), and above the threshold
// there is no swing at all.
TEST(RotatingField, AxisHoldSwingsBelowThresholdKeepsTheMeanRotation) {
  RotatingFieldLimits lim = testLimits();
  lim.hold_below_omega = 2.0;
  lim.hold_swing_amplitude = 0.6;
  lim.hold_swing_frequency = 2.0;
  const double dt = 1e-3, b = 0.008;
  for (const double omega : {0.0, 0.5, -1.0, 2.5}) {
    RotatingFieldSynthesizer s(lim);
    s.reset(Vec3::UnitZ(), Vec3::UnitX());
    s.setTarget(Vec3::UnitZ(), omega, b);
    for (int k = 0; k < 2000; ++k) s.step(dt);  // |B| and the swing amplitude settle
    const double a = 0.6 * std::max(0.0, 1 - std::abs(omega) / 2.0);
    EXPECT_NEAR(s.swingAmplitude(), a, 1e-12) << omega;
    // Unwrapped phase over two swing periods (1 s): the swing adds nothing on average.
    double unwrapped = 0, lo = 1e9, hi = -1e9;
    double prev = s.phase();
    const Vec3 b_start = s.field();
    for (int k = 0; k < 1000; ++k) {
      const Vec3 b0 = s.field();
      s.step(dt);
      ASSERT_EQ(s.axis(), Vec3::UnitZ());
      ASSERT_LE((s.field() - b0).norm(), b * s.rotationRateBound() * dt * (1 + 1e-6) + 1e-15);
      double d = s.phase() - prev;
      d -= 2 * kPi * std::round(d / (2 * kPi));
      unwrapped += d;
      prev = s.phase();
      lo = std::min(lo, unwrapped - omega * (k + 1) * dt);
      hi = std::max(hi, unwrapped - omega * (k + 1) * dt);
    }
    EXPECT_NEAR(unwrapped, omega * 1.0, 1e-9) << omega;            // whole periods: the mean is Omega's
    EXPECT_NEAR(hi - lo, 2 * a, 0.01 + 1e-9) << omega;              // the swing's peak to peak
    if (a == 0) EXPECT_NEAR((s.field() - Eigen::AngleAxisd(omega, Vec3::UnitZ()) * b_start).norm(), 0, 1e-9);
  }
}

// A 90 degree axis change takes (pi/2) / max_axis_rate and follows the great circle; e is parallel-transported
// (for Omega = 0 and e along the turn's rotation axis, e does not move at all).
TEST(RotatingField, AxisTurnsAlongGreatCircleAtRateLimit) {
  RotatingFieldLimits lim = testLimits();
  lim.max_axis_rate = 1.0;
  RotatingFieldSynthesizer s(lim);
  s.reset(Vec3::UnitZ(), Vec3::UnitY());
  s.setTarget(Vec3::UnitZ(), 0.0, 0.01);
  for (int k = 0; k < 1000; ++k) s.step(1e-3);
  ASSERT_DOUBLE_EQ(s.magnitude(), 0.01);
  s.setTarget(Vec3::UnitX(), 0.0, 0.01);
  const double dt = 1e-3;
  int steps = 0;
  while (!s.axisSettled() && steps < 5000) {
    s.step(dt);
    ++steps;
    // Stays on the great circle z -> x (y component zero), e (along y = the turn axis) unchanged.
    EXPECT_NEAR(s.axis().y(), 0.0, 1e-12);
    EXPECT_NEAR((s.direction() - Vec3::UnitY()).norm(), 0.0, 1e-12);
    EXPECT_NEAR(angleBetween(Vec3::UnitZ(), s.axis()), std::min(kPi / 2, steps * dt * 1.0), 1e-9);
  }
  EXPECT_EQ(steps, static_cast<int>(std::ceil((kPi / 2) / (1.0 * dt) - 1e-9)));
  EXPECT_EQ(s.axis(), Vec3::UnitX());
}

// In steady state the synthesised field is the closed form of a uniformly rotating field, and dB/dt its
// derivative b Omega (-u sin + w cos).
TEST(RotatingField, SteadyRotationMatchesClosedForm) {
  RotatingFieldSynthesizer s(testLimits());
  const Vec3 axis = Vec3(1, 2, -0.5).normalized();
  const double omega = 2 * kPi * 7.3;
  const double b = 0.0087;
  s.setTarget(axis, omega, b);
  ASSERT_TRUE(s.setPhaseReference(Vec3(0.3, -1, 2)));
  const double dt = 1e-3;
  for (int k = 0; k < 2000; ++k) s.step(dt);  // Omega needs 0.115 s, |B| 0.174 s
  ASSERT_DOUBLE_EQ(s.omega(), omega);
  ASSERT_DOUBLE_EQ(s.magnitude(), b);
  ASSERT_EQ(s.axis(), axis);
  const Vec3 u = s.direction();
  const Vec3 w = axis.cross(u);
  double max_err = 0, max_rate_err = 0;
  for (int k = 1; k <= 10000; ++k) {
    s.step(dt);
    const double t = k * dt;
    const Vec3 expected = b * (u * std::cos(omega * t) + w * std::sin(omega * t));
    const Vec3 expected_rate = b * omega * (-u * std::sin(omega * t) + w * std::cos(omega * t));
    max_err = std::max(max_err, (s.field() - expected).norm());
    max_rate_err = std::max(max_rate_err, (s.fieldRate() - expected_rate).norm());
    expectGeometry(s);
  }
  EXPECT_LT(max_err, 1e-11 * b);
  EXPECT_LT(max_rate_err, 1e-9 * b * omega);
}

// The phase reference applied at zero magnitude is taken at once: e = projection of the reference, and the
// field then rotates from there: B(t) = b (u cos + w sin) with u the projected reference.
TEST(RotatingField, PhaseReferenceAtZeroMagnitudeSetsPhase) {
  RotatingFieldLimits lim = testLimits();
  lim.max_omega_accel = 1e9;   // Omega reached in the first step
  lim.max_magnitude_rate = 1e3;
  RotatingFieldSynthesizer s(lim);
  const Vec3 axis = Vec3(0, 1, 1).normalized();
  s.setTarget(axis, 10.0, 0.01);
  ASSERT_TRUE(s.setPhaseReference(Vec3(1, 1, 0)));
  const Vec3 u = (Vec3(1, 1, 0) - Vec3(1, 1, 0).dot(axis) * axis).normalized();
  EXPECT_NEAR((s.direction() - u).norm(), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(s.phase(), 0.0);
  const Vec3 w = axis.cross(u);
  const double dt = 1e-3;
  // First step: Omega jumps 0 -> 10 (trapezoid: phase advances 5 dt), then 10 dt per step.
  s.step(dt);
  double phi = 5 * dt;
  EXPECT_NEAR((s.field() - 0.01 * (u * std::cos(phi) + w * std::sin(phi))).norm(), 0.0, 1e-15);
  for (int k = 0; k < 500; ++k) {
    s.step(dt);
    phi += 10 * dt;
  }
  EXPECT_NEAR((s.field() - 0.01 * (u * std::cos(phi) + w * std::sin(phi))).norm(), 0.0, 1e-14);
  EXPECT_NEAR(s.phase(), std::fmod(phi, 2 * kPi), 1e-12);
}

// With a non-zero field the phase reference is slewed in at max_phase_rate, never jumped; Omega = 0 is a
// static field, so the end state is exactly the projected reference.
TEST(RotatingField, PhaseReferenceSlewsWhenFieldIsOn) {
  RotatingFieldLimits lim = testLimits();
  lim.max_phase_rate = 2.0;
  RotatingFieldSynthesizer s(lim);
  s.reset(Vec3::UnitZ(), Vec3::UnitX());
  s.setTarget(Vec3::UnitZ(), 0.0, 0.01);
  for (int k = 0; k < 300; ++k) s.step(1e-3);
  ASSERT_DOUBLE_EQ(s.magnitude(), 0.01);
  // Static field (Omega = 0) stays exactly along e.
  EXPECT_NEAR((s.field() - 0.01 * Vec3::UnitX()).norm(), 0.0, 1e-16);
  ASSERT_TRUE(s.setPhaseReference(Vec3(-1, -1, 5)));   // projection: 225 degrees -> shorter way is -135
  EXPECT_NEAR(s.remainingPhaseCorrection(), -3 * kPi / 4, 1e-12);
  const double dt = 1e-3;
  int steps = 0;
  while (s.remainingPhaseCorrection() != 0.0 && steps < 10000) {
    const Vec3 b0 = s.field();
    s.step(dt);
    EXPECT_LE((s.field() - b0).norm(), 0.01 * lim.max_phase_rate * dt * (1 + 1e-9));
    ++steps;
  }
  EXPECT_EQ(steps, static_cast<int>(std::ceil((3 * kPi / 4) / (2.0 * dt) - 1e-9)));
  EXPECT_NEAR((s.direction() - Vec3(-1, -1, 0).normalized()).norm(), 0.0, 1e-12);
  for (int k = 0; k < 100; ++k) s.step(dt);
  EXPECT_NEAR((s.direction() - Vec3(-1, -1, 0).normalized()).norm(), 0.0, 1e-12);
  // References parallel to the axis, zero or non-finite are refused.
  EXPECT_FALSE(s.setPhaseReference(Vec3(0, 0, 3)));
  EXPECT_FALSE(s.setPhaseReference(Vec3::Zero()));
  EXPECT_FALSE(s.setPhaseReference(Vec3(NAN, 0, 1)));
}

// The axis turn preserves the phase reference's meaning: a reference sent together with a new axis ends at
// its projection on the plane normal to the new axis once the turn and the slew are done.
TEST(RotatingField, PhaseReferenceDuringAxisTurn) {
  RotatingFieldSynthesizer s(testLimits());
  s.reset(Vec3::UnitZ(), Vec3::UnitX());
  s.setTarget(Vec3::UnitZ(), 0.0, 0.01);
  for (int k = 0; k < 300; ++k) s.step(1e-3);
  const Vec3 axis = Vec3(1, 0, 1).normalized();
  s.setTarget(axis, 0.0, 0.01);
  ASSERT_TRUE(s.setPhaseReference(Vec3(0, 1, 0)));
  for (int k = 0; k < 3000; ++k) s.step(1e-3);
  EXPECT_TRUE(s.axisSettled());
  EXPECT_NEAR((s.direction() - Vec3::UnitY()).norm(), 0.0, 1e-9);
}

// Ramp to zero at rate r from magnitude m reaches exactly 0 after m / r (within one step) and holds.
TEST(RotatingField, RampToZeroReachesExactZero) {
  RotatingFieldSynthesizer s(testLimits());
  s.setTarget(Vec3(1, -1, 0.2).normalized(), 50.0, 0.011);
  const double dt = 1e-3;
  for (int k = 0; k < 1000; ++k) s.step(dt);
  ASSERT_DOUBLE_EQ(s.magnitude(), 0.011);
  const double rate = 0.04;
  s.rampToZero(rate);
  const int expected = static_cast<int>(std::ceil(0.011 / (rate * dt)));  // 275 steps = 0.275 s
  int steps = 0;
  while (!s.isZero() && steps < 10000) {
    const double m0 = s.magnitude();
    s.step(dt);
    EXPECT_LE(m0 - s.magnitude(), rate * dt * (1 + 1e-12));
    ++steps;
  }
  EXPECT_GE(steps, expected - 1);
  EXPECT_LE(steps, expected + 1);
  EXPECT_EQ(s.magnitude(), 0.0);
  for (int k = 0; k < 100; ++k) {
    s.step(dt);
    EXPECT_EQ(s.field(), Vec3::Zero());
  }
  // The default rate comes from the limits.
  s.setTarget(Vec3::UnitZ(), 0.0, 0.008);
  for (int k = 0; k < 1000; ++k) s.step(dt);
  s.rampToZero();
  steps = 0;
  while (!s.isZero() && steps < 10000) {
    s.step(dt);
    ++steps;
  }
  EXPECT_NEAR(steps * dt, 0.008 / testLimits().ramp_down_rate, 1.5 * dt);
}

// At zero magnitude a new axis is taken at once (no field to keep continuous); Omega and |B| still slew.
TEST(RotatingField, ZeroFieldTakesNewAxisAtOnce) {
  RotatingFieldSynthesizer s(testLimits());
  s.setTarget(Vec3::UnitX(), 100.0, 0.01);
  EXPECT_EQ(s.axis(), Vec3::UnitX());
  expectGeometry(s);
  s.step(1e-3);
  EXPECT_NEAR(s.omega(), 400 * 1e-3, 1e-12);
  EXPECT_NEAR(s.magnitude(), 0.05 * 1e-3, 1e-15);
}

// dB/dt is the derivative of the synthesised trajectory also during turns, phase slews and Omega slews: the
// backward difference of the field over each step matches it to O(Omega dt) (dropping the turn term would
// be off by (pi/2)/60 = 2.6 %, the phase-slew term by 5 %).
TEST(RotatingField, FieldRateMatchesFiniteDifference) {
  RotatingFieldLimits lim = testLimits();
  lim.max_omega_accel = 100;
  RotatingFieldSynthesizer s(lim);
  s.setTarget(Vec3::UnitZ(), 30.0, 0.01);
  for (int k = 0; k < 400; ++k) s.step(1e-3);  // |B| settled (0.2 s), Omega still slewing
  s.setTarget(Vec3(1, 1, 0).normalized(), 60.0, 0.01);
  ASSERT_TRUE(s.setPhaseReference(Vec3(0, 0, 1)));
  const double dt = 1e-5;
  double worst = 0;
  for (int k = 0; k < 20000; ++k) {
    const Vec3 before = s.field();
    s.step(dt);
    ASSERT_FALSE(s.axisSettled());
    const Vec3 backward = (s.field() - before) / dt;
    worst = std::max(worst, (backward - s.fieldRate()).norm() / (0.01 * 60.0));
  }
  EXPECT_LT(worst, 1e-3);
}

}  // namespace
}  // namespace rotamag
