// Least-squares moment fits vs synthetic samples of known moment (seed protocol: axial samples 30-140 mm,
// 100 per mm, R^2 = 0.999, |m_a| = 12.7 A m^2) and the N42 remanence of the seed's cylinder.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "rotamag/magnet/dipole_field.h"
#include "rotamag/magnet/moment_fit.h"

namespace rotamag::magnet {
namespace {

TEST(MomentFit, SeedProtocolAxialSamplesWithNoise) {
  // Actuator spin axis z, moment along x (diametric); samples on the spin axis (axial position).
  const Vec3 m_true = kSeedActuatorMoment * Vec3::UnitX();
  std::mt19937 g(41);
  std::normal_distribution<double> noise(0.0, 2e-5);  // 20 µT sensor noise
  std::vector<Vec3> pos, b;
  std::vector<double> r, bmag;
  for (int i = 0; i <= 11000; ++i) {
    const double z = 0.030 + i * 1e-5;
    pos.emplace_back(0, 0, z);
    b.push_back(dipoleFieldB(m_true, pos.back()) + Vec3(noise(g), noise(g), noise(g)));
    r.push_back(z);
    bmag.push_back(dipoleFieldB(m_true, pos.back()).norm() + noise(g));
  }
  const MomentFit vec = fitDipoleMoment(pos.data(), b.data(), pos.size());
  ASSERT_TRUE(vec.ok);
  EXPECT_NEAR(vec.magnitude, 12.7, 0.01);
  EXPECT_GT(vec.r_squared, 0.99);
  const MomentFit dir = fitDipoleMomentMagnitude(pos.data(), b.data(), pos.size(), Vec3::UnitX());
  EXPECT_NEAR(dir.magnitude, 12.7, 0.01);
  const MomentFit line = fitMomentFromLineMagnitudes(r.data(), bmag.data(), r.size(), 1.0);
  ASSERT_TRUE(line.ok);
  EXPECT_NEAR(line.magnitude, 12.7, 0.01);
  EXPECT_GT(line.r_squared, 0.99);
  // Fitting the axial data with the wrong line factor (k = 2, along the moment) halves the moment.
  EXPECT_NEAR(fitMomentFromLineMagnitudes(r.data(), bmag.data(), r.size(), 2.0).magnitude, 6.35, 0.01);
}

TEST(MomentFit, ExactRecoveryOffAxis) {
  const Vec3 m_true(3.0, -7.5, 9.1);
  std::mt19937 g(42);
  std::normal_distribution<double> n;
  std::vector<Vec3> pos, b;
  for (int i = 0; i < 50; ++i) {
    pos.push_back((0.04 + 0.002 * i) * Vec3(n(g), n(g), n(g)).normalized());
    b.push_back(dipoleFieldB(m_true, pos.back()));
  }
  const MomentFit f = fitDipoleMoment(pos.data(), b.data(), pos.size());
  EXPECT_LT((f.moment - m_true).norm(), 1e-9 * m_true.norm());
  EXPECT_NEAR(f.r_squared, 1.0, 1e-12);
}

TEST(MomentFit, SeedMomentVsN42Remanence) {
  // N42: Br = 1.28-1.32 T -> 13.1-13.5 A m^2 for the 25.4 x 25.4 mm cylinder; the seed's fitted 12.7
  // (and ch.5's 12.6) implies Br ≈ 1.24 T, 4-6 % below the nominal grade.
  const double lo = cylinderMomentFromRemanence(1.28, kSeedActuatorDiameter, kSeedActuatorLength);
  const double hi = cylinderMomentFromRemanence(1.32, kSeedActuatorDiameter, kSeedActuatorLength);
  EXPECT_NEAR(lo, 13.1, 0.1);
  EXPECT_NEAR(hi, 13.5, 0.1);
  EXPECT_LT(kSeedActuatorMoment, lo);
  EXPECT_GT(kSeedActuatorMoment, 0.9 * lo);
}

}  // namespace
}  // namespace rotamag::magnet
