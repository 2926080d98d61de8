// Field magnitude, range and angular speed (ch.4 eqs 14-17) vs brute-force sampling and finite differences;
// the seed's |m_a| = 12.7 A m^2 at 100 mm (fig.5 poses); eq 20 vs integrated device phase dynamics.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "rotamag/magnet/device_phase.h"
#include "rotamag/magnet/dipole_field.h"
#include "rotamag/magnet/field_rotation.h"

namespace rotamag::magnet {
namespace {

Vec3 randomUnit(std::mt19937& g) {
  std::normal_distribution<double> n;
  return Vec3(n(g), n(g), n(g)).normalized();
}

Vec3 moment(const Vec3& w_a, double m, double th) {
  const Vec3 a = w_a.normalized(), u = a.unitOrthogonal(), v = a.cross(u);
  return m * (std::cos(th) * u + std::sin(th) * v);
}

FieldRange sampledRange(double m, const Vec3& w_a, const Vec3& p, int n = 200000) {
  FieldRange r{1e300, 0.0};
  for (int k = 0; k < n; ++k) {
    const double h = dipoleFieldH(moment(w_a, m, 2 * kPi * k / n), p).norm();
    r.h_min = std::min(r.h_min, h);
    r.h_max = std::max(r.h_max, h);
  }
  return r;
}

TEST(FieldRotation, MagnitudeAndRangeVsSampling) {
  std::mt19937 g(31);
  for (int i = 0; i < 20; ++i) {
    const Vec3 w_a = randomUnit(g), p = 0.1 * randomUnit(g);
    const Vec3 m = moment(w_a, 12.7, 0.7 * i);
    EXPECT_NEAR(fieldMagnitude(m, p), dipoleFieldH(m, p).norm(), 1e-12 * dipoleFieldH(m, p).norm());  // eq 14
    const FieldRange fr = fieldRange(12.7, w_a, p), sr = sampledRange(12.7, w_a, p);
    EXPECT_NEAR(fr.h_min, sr.h_min, 1e-8 * fr.h_min);  // eq 15
    EXPECT_NEAR(fr.h_max, sr.h_max, 1e-8 * fr.h_max);  // eq 16 with p̃
  }
}

TEST(FieldRotation, SeedFig5MagnitudesAt100mm) {
  // mu0/(4 pi) * 12.7 / 0.1^3 = 1.270 mT (the seed prints no field values in the text: fig.5's axes were lost).
  const double b0 = kMu0 * 12.7 / (4 * kPi * 1e-3);
  EXPECT_NEAR(b0, 1.270e-3, 1e-9);
  const Vec3 w_a = Vec3::UnitX();
  const FieldRange r1 = fieldRange(12.7, w_a, Vec3(0, 0.1, 0));  // radial: 1.270 .. 2.540 mT
  EXPECT_NEAR(kMu0 * r1.h_min, 1.270e-3, 1e-9);
  EXPECT_NEAR(kMu0 * r1.h_max, 2.540e-3, 1e-9);
  const Vec3 p2(0.08161, 0.05779, 0);  // magic angle: 1.270 .. 1.796 mT (= sqrt(2) * 1.270)
  const FieldRange r2 = fieldRange(12.7, w_a, p2), s2 = sampledRange(12.7, w_a, p2);
  EXPECT_NEAR(kMu0 * r2.h_max, 1.796e-3, 1e-6);
  EXPECT_NEAR(r2.h_max, s2.h_max, 1e-8 * r2.h_max);
  // eq 16 as printed (sqrt(1 + 3 |p̂|^2) = 2) would give 2.540 mT here: refuted by the sampling.
  EXPECT_GT(std::abs(2.0 * r2.h_min - s2.h_max), 0.1 * s2.h_max);
}

TEST(FieldRotation, Eq17VsFiniteDifferenceOfFieldDirection) {
  std::mt19937 g(32);
  for (int i = 0; i < 200; ++i) {
    const Vec3 w_a = randomUnit(g), p = 0.1 * randomUnit(g);
    const double th = 6.28 * i / 200.0, speed = 3.0, dth = 1e-5;
    const Vec3 ha = dipoleFieldH(moment(w_a, 12.7, th - dth), p).normalized();
    const Vec3 hb = dipoleFieldH(moment(w_a, 12.7, th + dth), p).normalized();
    const double fd = std::asin(ha.cross(hb).norm()) / (2.0 * dth / speed);
    EXPECT_NEAR(fieldAngularSpeed(moment(w_a, 12.7, th), w_a, p, speed), fd, 1e-7 * fd);
  }
}

ConstantSpinSetup setupAt(const Vec3& p, const Vec3& w_a) {
  ConstantSpinSetup s;
  s.p = p;
  s.w_a = w_a;
  s.m_a_norm = 12.7;
  s.m_d_norm = 0.25;  // ~6.35 mm N52 cube
  s.c = 2e-5;
  return s;
}

TEST(FieldRotation, Eq20JustBelowIsSynchronousEverywhere) {
  std::mt19937 g(33);
  for (int i = 0; i < 6; ++i) {
    const ConstantSpinSetup s = setupAt(0.1 * randomUnit(g), randomUnit(g));
    const double w20 = maxSyncActuatorSpeed(s.m_d_norm, s.c, s.m_a_norm, s.w_a, s.p);
    const ConstantSpinResult r = simulateConstantSpin(s, 0.99 * w20, 30, 512);
    EXPECT_FALSE(r.stepped_out);
    EXPECT_LT(r.max_lag, 0.5 * kPi);  // eq 19 holds at every instant -> lag never reaches 90°
  }
}

TEST(FieldRotation, Eq20IsTheStepOutAtAxialPositions) {
  const Vec3 w_a = Vec3(0.0, 0.6, 0.8);
  const ConstantSpinSetup s = setupAt(0.1 * w_a, w_a);
  const double w20 = maxSyncActuatorSpeed(s.m_d_norm, s.c, s.m_a_norm, s.w_a, s.p);
  EXPECT_FALSE(simulateConstantSpin(s, 0.99 * w20, 40).stepped_out);
  EXPECT_TRUE(simulateConstantSpin(s, 1.01 * w20, 40).stepped_out);
  EXPECT_NEAR(constantSpinStepOutSpeed(s), w20, 1e-4 * w20);
}

TEST(FieldRotation, Eq20IsConservativeOffAxis) {
  // Radial (fig.5 p1) and magic-angle (fig.5 p2) poses: just above eq 20 the device stays synchronous; it
  // steps out only above the numerically found threshold, checked on both sides by direct simulation.
  for (const Vec3& p : {Vec3(0, 0.1, 0), Vec3(0.08165, 0.05774, 0)}) {
    const ConstantSpinSetup s = setupAt(p, Vec3::UnitX());
    const double w20 = maxSyncActuatorSpeed(s.m_d_norm, s.c, s.m_a_norm, s.w_a, s.p);
    EXPECT_FALSE(simulateConstantSpin(s, 1.01 * w20, 40).stepped_out);
    const double wso = constantSpinStepOutSpeed(s, 1e-6);
    EXPECT_GT(wso, 1.2 * w20);
    EXPECT_FALSE(simulateConstantSpin(s, 0.99 * wso, 80).stepped_out);
    EXPECT_TRUE(simulateConstantSpin(s, 1.01 * wso, 80).stepped_out);
    std::printf("  |p̂·w_a| = %.4f: eq 20 = %.4f rad/s, true constant-spin step-out = %.4f rad/s (x%.3f)\n",
                std::abs(p.normalized().x()), w20, wso, wso / w20);
  }
}

}  // namespace
}  // namespace rotamag::magnet
