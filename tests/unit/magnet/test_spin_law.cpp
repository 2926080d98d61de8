// Ch.5 spin law (eqs 1-3): period / mean frequency vs quadrature and the seed's 0.41 K_hat; K vs the dipole
// field; eq 3 re-derived from the ch.4 dipole functions; lag dynamics vs asin(K_hat/K) and vs an independent
// dipole-field simulation.
#include <gtest/gtest.h>

#include <cmath>

#include "rotamag/magnet/dipole_field.h"
#include "rotamag/magnet/rk4.h"
#include "rotamag/magnet/spin_law.h"

namespace rotamag::magnet {
namespace {

TEST(SpinLaw, PeriodIntegralClosedFormVsQuadrature) {
  // Periodic trapezoid rule (exponentially convergent for this analytic integrand).
  double q = 0.0;
  const int n = 4096;
  for (int i = 0; i < n; ++i) q += std::pow(1.0 + 3.0 * std::pow(std::cos(2 * kPi * i / n), 2), -1.5);
  q *= 2 * kPi / n;
  EXPECT_NEAR(spinLawPeriodIntegral(), q, 1e-13);
  EXPECT_NEAR(spinLawPeriodIntegral(), 2.4221120551, 1e-9);
}

TEST(SpinLaw, MeanFrequencyIsAbout041KHat) {
  EXPECT_NEAR(spinLawMeanFrequency(1.0), 0.41, 0.005);  // seed: f ≈ 0.41 K_hat Hz
  EXPECT_NEAR(spinLawMeanFrequency(3.0), 1.23, 0.01);    // seed fig.4: K_hat = 3.0 <-> 1.23 Hz
  // Integrate theta' = eq 3 with RK4 for one computed period: theta advances by exactly 2 pi.
  using Vec1 = Eigen::Matrix<double, 1, 1>;
  const double kh = 2.5, T = spinLawPeriod(kh);
  const int n = 20000;
  Vec1 x(0.0);
  auto f = [&](double, const Vec1& y) { return Vec1(spinLawRate(kh, y(0))); };
  for (int i = 0; i < n; ++i) x = rk4Step(f, i * T / n, x, T / n);
  EXPECT_NEAR(x(0), 2 * kPi, 1e-9);
  // Rate range K_hat .. 8 K_hat (seed).
  EXPECT_NEAR(spinLawRate(kh, 0.5 * kPi), kh, 1e-12);
  EXPECT_NEAR(spinLawRate(kh, 0.0), 8 * kh, 1e-12);
}

TEST(SpinLaw, Eq3KeepsTheDevice90DegreesBehindTheField) {
  // With theta' from eq 3 and K from eq 3's prefactor, the field's angular rate (finite difference of the
  // dipole field direction, ch.4 eq 3) equals the rate |m||B|/c of a device lagging 90° (ch.5 eq 2).
  const double md = 0.05, mm = 12.6, d = 0.09, c = 2e-6;
  const double k = speedCoefficient(md, mm, d, c);
  const Vec3 p = d * Vec3::UnitZ();
  auto b = [&](double th) { return dipoleFieldB(mm * Vec3(0, -std::sin(th), std::cos(th)), p); };
  for (double th = 0.05; th < 2 * kPi; th += 0.3) {
    const double dth = 1e-6;
    const Vec3 ba = b(th - dth).normalized(), bb = b(th + dth).normalized();
    const double dpsi_dth = std::asin(-ba.cross(bb).x()) / (2 * dth);  // about -x (z toward y)
    const double field_rate = dpsi_dth * spinLawRate(k, th);
    const double device_rate = md * b(th).norm() / c;  // sin(90°) = 1
    EXPECT_NEAR(field_rate, device_rate, 1e-7 * device_rate);
    // Field angle helper vs atan2 of the dipole field.
    const double psi = std::atan2(b(th).y(), b(th).z());
    EXPECT_NEAR(std::remainder(spinLawFieldAngle(th) - psi, 2 * kPi), 0.0, 1e-12);
  }
}

// Independent simulation: dipole field (ch.4 eq 3) and torque (m x B, about -x) with physical parameters.
double dipoleSimFinalLag(double md, double mm, double d, double c, double k_hat, double lag0, double t_end,
                         double dt) {
  using Vec2 = Eigen::Vector2d;
  const Vec3 p = d * Vec3::UnitZ();
  auto rhs = [&](double, const Vec2& x) {
    const Vec3 m_a = mm * Vec3(0, -std::sin(x(0)), std::cos(x(0)));
    const Vec3 m_d = md * Vec3(0, std::sin(x(1)), std::cos(x(1)));
    return Vec2(spinLawRate(k_hat, x(0)), -dipoleTorque(m_a, m_d, p).x() / c);
  };
  Vec2 x(0.0, -lag0);
  const long n = std::lround(t_end / dt);
  for (long i = 0; i < n; ++i) x = rk4Step(rhs, i * dt, x, dt);
  const Vec3 bb = dipoleFieldB(mm * Vec3(0, -std::sin(x(0)), std::cos(x(0))), p);
  double lag = std::atan2(bb.y(), bb.z()) - x(1);
  return std::remainder(lag, 2 * kPi);
}

TEST(SpinLaw, LagDynamicsSteadyBelowKAndStepOutAbove) {
  const double md = 0.05, mm = 12.6, d = 0.09, c = 2e-6;
  const double k = speedCoefficient(md, mm, d, c);
  EXPECT_NEAR(k, kMu0 * md * mm / (8 * kPi * d * d * d * c), 1e-12 * k);
  const double dt = 0.005 / k;  // theta steps <= 8 K_hat dt = 0.04 rad
  for (double ratio : {0.0, 0.3, 0.7, 0.95}) {
    const SpinLawLagResult r = simulateSpinLawLag(ratio * k, k, 1.0, 60.0 / k, dt);
    EXPECT_FALSE(r.stepped_out);
    EXPECT_NEAR(r.final_lag, std::asin(ratio), 1e-6) << ratio;
    EXPECT_NEAR(r.final_lag, spinLawSteadyLag(ratio * k, k), 1e-6);
    if (ratio > 0) {
      EXPECT_NEAR(std::remainder(r.final_lag - dipoleSimFinalLag(md, mm, d, c, ratio * k, 1.0, 60.0 / k, dt),
                                 2 * kPi), 0.0, 1e-6);
    }
  }
  // K_hat = K: the lag creeps up to 90° (semi-stable, algebraic approach) and never slips.
  const SpinLawLagResult eq = simulateSpinLawLag(k, k, 0.0, 400.0 / k, dt);
  EXPECT_FALSE(eq.stepped_out);
  EXPECT_LT(eq.max_lag, 0.5 * kPi + 1e-9);
  EXPECT_GT(eq.final_lag, 0.5 * kPi - 0.01);
  // K_hat > K: no steady state; the lag drifts by more than a full turn.
  EXPECT_TRUE(std::isnan(spinLawSteadyLag(1.05 * k, k)));
  const SpinLawLagResult so = simulateSpinLawLag(1.05 * k, k, 0.0, 100.0 / k, dt);
  EXPECT_TRUE(so.stepped_out);
  EXPECT_GT(so.final_lag, 2 * kPi);
  // Drift rate check vs the reduced equation d alpha/dt = 2 sqrt(1+3cos^2)(K_hat - K sin alpha): the time
  // for one slip is ∮ d alpha / (K_hat - K sin alpha) in the s-weighted clock; just check monotone growth.
  const SpinLawLagResult so2 = simulateSpinLawLag(1.5 * k, k, 0.0, 100.0 / k, dt);
  EXPECT_GT(so2.final_lag, so.final_lag);
}

}  // namespace
}  // namespace rotamag::magnet
