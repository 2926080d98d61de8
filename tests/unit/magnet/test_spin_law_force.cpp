// Force under the ch.5 spin law: eq 4 vs the ch.4 dipole force, the seed's 94.3-100 % band, Omega x p
// direction, and cycle averages vs a time-domain RK4 integration.
#include <gtest/gtest.h>

#include <cmath>

#include "rotamag/magnet/dipole_field.h"
#include "rotamag/magnet/rk4.h"
#include "rotamag/magnet/spin_law.h"
#include "rotamag/magnet/spin_law_force.h"

namespace rotamag::magnet {
namespace {

constexpr double kMd = 0.05, kMa = 12.6, kD = 0.09;

Vec3 forceAtLag(double th, double alpha) {
  const Vec3 m_a = kMa * Vec3(0, -std::sin(th), std::cos(th));
  const double phi = spinLawFieldAngle(th) - alpha;
  return dipoleForce(m_a, kMd * Vec3(0, std::sin(phi), std::cos(phi)), kD * Vec3::UnitZ());
}

TEST(SpinLawForce, Eq4MatchesDipoleForceAt90DegreesLag) {
  for (double th = 0.0; th < 2 * kPi; th += 0.1) {
    const Vec3 f = forceAtLag(th, 0.5 * kPi);
    const double fl = spinLawLateralForce(kMd, kMa, kD, th);
    EXPECT_NEAR(-f.y(), fl, 1e-12 * fl);
    EXPECT_NEAR(f.z(), 0.0, 1e-12 * fl);  // no attractive component
    EXPECT_NEAR(f.x(), 0.0, 1e-12 * fl);
    // Direction Omega x p̂ with Omega = +x, p̂ = +z: -y.
    EXPECT_GT(f.dot(Vec3::UnitX().cross(Vec3::UnitZ())), 0.0);
  }
}

TEST(SpinLawForce, LateralForceWithin943To100PercentOfPeak) {
  const double peak = 3 * kMu0 * kMd * kMa / (4 * kPi * std::pow(kD, 4));
  double lo = 1e300, hi = 0.0;
  for (int i = 0; i < 100000; ++i) {
    const double r = -forceAtLag(2 * kPi * i / 100000, 0.5 * kPi).y() / peak;  // from the dipole force
    lo = std::min(lo, r);
    hi = std::max(hi, r);
  }
  EXPECT_NEAR(lo, 0.943, 0.0005);  // seed: 94.3 %; exact min 2 sqrt(2)/3 at cos^2 = 1/3
  EXPECT_NEAR(lo, 2 * std::sqrt(2.0) / 3, 1e-9);
  EXPECT_NEAR(hi, 1.0, 1e-12);     // seed: 100 %
}

// Time average by integrating theta(t) (eq 3) with RK4 over one period and the rectangle rule on F(theta(t)).
SpinLawMeanForce timeAverage(double ratio) {
  using Vec1 = Eigen::Matrix<double, 1, 1>;
  const double kh = 1.0, T = spinLawPeriod(kh);
  const int n = 4000;
  Vec1 x(0.0);
  auto f = [&](double, const Vec1& y) { return Vec1(spinLawRate(kh, y(0))); };
  Vec3 sum = Vec3::Zero();
  for (int i = 0; i < n; ++i) {
    sum += forceAtLag(x(0), std::asin(ratio));
    x = rk4Step(f, i * T / n, x, T / n);
  }
  sum /= n;
  return {-sum.y(), -sum.z()};
}

TEST(SpinLawForce, CycleAveragesVsTimeIntegration) {
  double prev_lat = -1.0, prev_att = 1e300;
  for (double ratio : {0.0, 0.25, 0.5, 0.75, 0.9, 1.0}) {
    const SpinLawMeanForce q = spinLawCycleAveragedForce(kMd, kMa, kD, ratio);
    const SpinLawMeanForce t = timeAverage(ratio);
    const double scale = 3 * kMu0 * kMd * kMa / (4 * kPi * std::pow(kD, 4));
    EXPECT_NEAR(q.lateral, t.lateral, 1e-8 * scale) << ratio;
    EXPECT_NEAR(q.attractive, t.attractive, 1e-8 * scale) << ratio;
    // Seed: as K_hat -> K the lateral average increases and the attractive one decreases (to 0 at K).
    EXPECT_GT(q.lateral, prev_lat);
    EXPECT_LT(q.attractive, prev_att);
    prev_lat = q.lateral;
    prev_att = q.attractive;
    std::printf("  K_hat/K = %.2f: mean lateral %.4f, attractive %.4f (x 3mu0|m||M|/4pi d^4)\n", ratio,
                q.lateral / scale, q.attractive / scale);
  }
  EXPECT_NEAR(spinLawCycleAveragedForce(kMd, kMa, kD, 1.0).attractive, 0.0, 1e-15);
  EXPECT_GT(spinLawCycleAveragedForce(kMd, kMa, kD, 0.0).attractive, 0.0);  // quasi-static: attracts
}

}  // namespace
}  // namespace rotamag::magnet
