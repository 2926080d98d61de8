// Prolate-spheroid demagnetising factors (closed form) vs quadrature of the general ellipsoid integrals
//   N_i = (a b c / 2) ∫_0^∞ ds / ((a_i^2 + s) sqrt((a^2 + s)(b^2 + s)(c^2 + s))),
// the sphere, n_a + 2 n_r = 1, and the needle asymptote; apparent susceptibility (eq 1) vs solving
// M = chi (h - N M) directly.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "rotamag/stepout/apparent_susceptibility.h"
#include "rotamag/stepout/demagnetization.h"
#include "rotamag/util/types.h"

namespace rotamag::stepout {
namespace {

// With u = (a^2 + s)^(-1/2) (a semi-major, b = c semi-minor) the integrals become smooth on [0, 1/a]:
//   N_a = a b^2 ∫ u^2 / (1 + (b^2 - a^2) u^2) du,   N_r = a b^2 ∫ u^2 / (1 + (b^2 - a^2) u^2)^2 du.
DemagnetizationFactors quadrature(double r) {
  const double a = r, b = 1.0, d = b * b - a * a;
  const int n = 200000;  // composite Simpson
  const double h = (1.0 / a) / n;
  double sa = 0, sr = 0;
  for (int i = 0; i <= n; ++i) {
    const double u = i * h, w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    const double q = 1.0 + d * u * u;
    sa += w * u * u / q;
    sr += w * u * u / (q * q);
  }
  return {a * b * b * sa * h / 3, a * b * b * sr * h / 3};
}

TEST(Demagnetization, ClosedFormVsQuadrature) {
  // Both sides of the series / closed-form switch at e^2 = 1e-4 (r = 1.00005).
  for (double r : {1.0, 1.00004, 1.00006, 1.005, 1.01, 1.5, 2.0, 3.0, 5.0, 10.0, 50.0}) {
    const double tol = r <= 10 ? 1e-11 : 1e-7;  // the quadrature's own error at r = 50 (sharp integrand)
    const auto n = prolateDemagnetization(r);
    const auto q = quadrature(r);
    EXPECT_NEAR(n.axial, q.axial, tol) << r;
    EXPECT_NEAR(n.radial, q.radial, tol) << r;
    EXPECT_NEAR(n.axial + 2 * n.radial, 1.0, 1e-14) << r;
    EXPECT_LE(n.axial, 1.0 / 3.0 + 1e-15);
  }
  EXPECT_NEAR(prolateDemagnetization(1.0).axial, 1.0 / 3.0, 1e-15);
  // Long needle: n_a ~ (ln 2r - 1) / r^2.
  const double r = 1e3;
  EXPECT_NEAR(prolateDemagnetization(r).axial * r * r, std::log(2 * r) - 1, 0.01);
}

TEST(ApparentSusceptibility, Eq1SolvesTheDemagnetisingFieldProblem) {
  const auto n = prolateDemagnetization(3.0);
  for (double chi : {0.5, 10.0, 1e4}) {
    const auto x = apparentSusceptibility(chi, n.axial, n.radial);
    // Solve (I + chi N) M = chi h for a field at 35° to the major axis (Eigen LU) and compare with X h.
    const double al = 35.0 * kPi / 180.0;
    Eigen::Matrix2d a = Eigen::Matrix2d::Identity() + chi * Eigen::Vector2d(n.axial, n.radial).asDiagonal().toDenseMatrix();
    const Eigen::Vector2d h(std::cos(al), std::sin(al));
    const Eigen::Vector2d m = a.lu().solve(chi * h);
    EXPECT_NEAR(m.x(), x.axial * h.x(), 1e-12 * m.norm()) << chi;
    EXPECT_NEAR(m.y(), x.radial * h.y(), 1e-12 * m.norm()) << chi;
    EXPECT_GT(x.axial, x.radial);  // the major axis is the easy axis
  }
  // chi -> infinity: 1 / n.
  const auto big = apparentSusceptibility(1e12, n.axial, n.radial);
  EXPECT_NEAR(big.axial, 1 / n.axial, 1e-6 / n.axial);
}

}  // namespace
}  // namespace rotamag::stepout
