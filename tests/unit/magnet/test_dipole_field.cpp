// Point-dipole field, gradient, force and torque (ch.4 eqs 1-3, 21; ch.5 eq 1) vs independent computations:
// the scalar potential, central finite differences, the dipole energy, and Maxwell (div B = curl B = 0).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "rotamag/magnet/dipole_field.h"

namespace rotamag::magnet {
namespace {

Vec3 randomUnit(std::mt19937& g) {
  std::normal_distribution<double> n;
  return Vec3(n(g), n(g), n(g)).normalized();
}

// Independent: H = -grad(Phi), Phi = m·p / (4 pi |p|^3).
double potential(const Vec3& m, const Vec3& p) { return m.dot(p) / (4.0 * kPi * std::pow(p.norm(), 3)); }

Mat3 fdJacobianH(const Vec3& m, const Vec3& p, double h) {
  Mat3 j;
  for (int k = 0; k < 3; ++k) {
    const Vec3 d = h * Vec3::Unit(k);
    j.col(k) = (dipoleFieldH(m, p + d) - dipoleFieldH(m, p - d)) / (2.0 * h);
  }
  return j;
}

TEST(DipoleField, MatchesScalarPotential) {
  std::mt19937 g(1);
  for (int i = 0; i < 50; ++i) {
    const Vec3 m = 12.7 * randomUnit(g);
    const Vec3 p = (0.03 + 0.1 * i / 50.0) * randomUnit(g);
    const double h = 1e-6;
    Vec3 grad;
    for (int k = 0; k < 3; ++k)
      grad(k) = (potential(m, p + h * Vec3::Unit(k)) - potential(m, p - h * Vec3::Unit(k))) / (2.0 * h);
    const Vec3 hf = dipoleFieldH(m, p);
    EXPECT_LT((hf + grad).norm() / hf.norm(), 1e-7);
    EXPECT_LT((dipoleFieldB(m, p) - kMu0 * hf).norm(), 1e-18);
    EXPECT_LT((hf - dipoleMatrix(p) * m / (4.0 * kPi * std::pow(p.norm(), 3))).norm(), 1e-12 * hf.norm());
  }
}

TEST(DipoleField, Ch5Eq1Parameterisation) {
  // M(theta) = |M| [0, -sin, cos], p = d z  ->  B = mu0 |M| / (4 pi d^3) [0, sin, 2 cos].
  const double d = 0.09, mm = 12.6;
  for (double th = 0.0; th < 2.0 * kPi; th += 0.37) {
    const Vec3 b = dipoleFieldB(mm * Vec3(0.0, -std::sin(th), std::cos(th)), d * Vec3::UnitZ());
    const Vec3 ref = kMu0 * mm / (4.0 * kPi * d * d * d) * Vec3(0.0, std::sin(th), 2.0 * std::cos(th));
    EXPECT_LT((b - ref).norm(), 1e-12 * ref.norm());
  }
}

TEST(DipoleField, GradientVsFiniteDifferenceAndMaxwell) {
  std::mt19937 g(2);
  for (int i = 0; i < 50; ++i) {
    const Vec3 m = 10.0 * randomUnit(g);
    const Vec3 p = (0.04 + 0.002 * i) * randomUnit(g);
    const Mat3 gr = dipoleFieldGradientH(m, p);
    const Mat3 fd = fdJacobianH(m, p, 1e-6);
    EXPECT_LT((gr - fd).norm() / gr.norm(), 1e-7);
    // Maxwell from the finite-difference Jacobian alone: div B = 0, curl B = 0.
    EXPECT_LT(std::abs(fd.trace()) / fd.norm(), 1e-7);
    EXPECT_LT((fd - fd.transpose()).norm() / fd.norm(), 1e-7);
    EXPECT_LT((dipoleFieldGradientB(m, p) - kMu0 * gr).norm(), 1e-12 * kMu0 * gr.norm());
  }
}

TEST(DipoleField, ForceIsGradientOfMdDotB) {
  std::mt19937 g(3);
  for (int i = 0; i < 50; ++i) {
    const Vec3 m_a = 12.7 * randomUnit(g), m_d = 0.3 * randomUnit(g);
    const Vec3 p = (0.05 + 0.002 * i) * randomUnit(g);
    const double h = 1e-6;
    Vec3 fd;
    for (int k = 0; k < 3; ++k) {
      const Vec3 d = h * Vec3::Unit(k);
      fd(k) = (m_d.dot(dipoleFieldB(m_a, p + d)) - m_d.dot(dipoleFieldB(m_a, p - d))) / (2.0 * h);
    }
    const Vec3 f = dipoleForce(m_a, m_d, p);
    EXPECT_LT((f - fd).norm() / f.norm(), 1e-7);
    EXPECT_LT((dipoleForceMatrix(m_d, p) * m_a - f).norm(), 1e-12 * f.norm());  // eq 21 form
    // Newton's third law: the force on the actuator is -f.
    EXPECT_LT((dipoleForce(m_d, m_a, -p) + f).norm(), 1e-12 * f.norm());
  }
}

TEST(DipoleField, TorqueIsMinusAngularDerivativeOfEnergy) {
  std::mt19937 g(4);
  for (int i = 0; i < 30; ++i) {
    const Vec3 m_a = 12.7 * randomUnit(g), m_d = 0.2 * randomUnit(g);
    const Vec3 p = 0.1 * randomUnit(g);
    const Vec3 b = dipoleFieldB(m_a, p);
    const Vec3 tau = dipoleTorque(m_a, m_d, p);
    for (int k = 0; k < 3; ++k) {
      const double e = 1e-6;
      auto energy = [&](double a) { return -(Eigen::AngleAxisd(a, Vec3::Unit(k)) * m_d).dot(b); };
      const double dU = (energy(e) - energy(-e)) / (2.0 * e);
      EXPECT_NEAR(tau(k), -dU, 1e-7 * tau.norm() + 1e-20);
    }
  }
}

}  // namespace
}  // namespace rotamag::magnet
