// Soft-magnetic ellipsoid (seed ch.3 eqs 1, 2, 4): the capped magnetisation model against its defining
// properties (eq 1 below saturation; at saturation |M| = M_s along the internal field, the energy's minimum over
// the ball by a dense scan), the torque against mu0 v M x h, the step-out against a dense scan of the torque and
// against the two closed forms of eq 4 (with the factor the printed first line lacks), and the mean rotation
// under the body's own torque profile against RK4 integration of eq 2.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "lag_integration.h"
#include "rotamag/stepout/apparent_susceptibility.h"
#include "rotamag/stepout/demagnetization.h"
#include "rotamag/stepout/mean_rotation.h"
#include "rotamag/stepout/profile_mean_rotation.h"
#include "rotamag/stepout/soft_magnetization.h"
#include "rotamag/stepout/soft_stepout.h"
#include "rotamag/util/types.h"

namespace rotamag::stepout {
namespace {

// A nickel-like prolate body (aspect 3, chi = 1000, M_s = 4.85e5 A/m), 1e-15 m^3, drag 1e-18 N m s.
SoftBody body() {
  const auto n = prolateDemagnetization(3.0);
  return {1e-15, n.axial, n.radial, 1000.0, 4.85e5};
}
const double kDrag = 1e-18;

double crossTorque(const SoftBody& b, double field, double alpha) {
  const auto m = softMagnetization(b, field, alpha);
  return kMu0 * b.volume * (m.axial * field * std::sin(alpha) - m.radial * field * std::cos(alpha));
}

double scanMaxTorque(const SoftBody& b, double field) {
  double best = 0;
  for (double a = 0; a < 0.5 * kPi; a += 1e-4) best = std::max(best, softMagneticTorque(b, field, a));
  return best;
}

TEST(SoftStepOut, BelowSaturationIsEq1AndTheCorrectedEq4) {
  const SoftBody b = body();
  const double h = 0.5 * softLinearFieldLimit(b);
  const auto x = apparentSusceptibility(b.susceptibility, b.n_axial, b.n_radial);
  for (double a = 0; a < 2 * kPi; a += 0.1) {
    const auto m = softMagnetization(b, h, a);
    EXPECT_FALSE(m.saturated);
    EXPECT_NEAR(m.axial, x.axial * h * std::cos(a), 1e-12 * x.axial * h);
    EXPECT_NEAR(m.radial, x.radial * h * std::sin(a), 1e-12 * x.axial * h);
    const double amp = kMu0 * b.volume * h * h * (x.axial - x.radial) / 2;
    EXPECT_NEAR(softMagneticTorque(b, h, a), amp * std::sin(2 * a), 1e-10 * amp);  // eq 2, soft line
    EXPECT_NEAR(softMagneticTorque(b, h, a), crossTorque(b, h, a), 1e-10 * amp);
  }
  const double so = softStepOutRate(b, h, kDrag);
  EXPECT_NEAR(so, softStepOutRateBelowSaturation(b, h, kDrag), 1e-9 * so);
  EXPECT_NEAR(so, scanMaxTorque(b, h) / kDrag, 1e-8 * so);
  EXPECT_NEAR(softMaximumTorque(b, h).alpha, kPi / 4, 1e-4);
  // Quadratic in |h| (eq 4).
  EXPECT_NEAR(softStepOutRate(b, 0.5 * h, kDrag), so / 4, 1e-8 * so);
  // The printed eq 4, mu0 |n_a - n_r| v |h|^2 / c, lacks chi^2 / (2 (1 + n_a chi)(1 + n_r chi)) ~ 1 / (2 n_a n_r).
  const double printed = kMu0 * std::abs(b.n_axial - b.n_radial) * b.volume * h * h / kDrag;
  const double chi = b.susceptibility;
  EXPECT_NEAR(so / printed, chi * chi / (2 * (1 + b.n_axial * chi) * (1 + b.n_radial * chi)), 1e-8);
  EXPECT_NEAR(so / printed, 1 / (2 * b.n_axial * b.n_radial), 0.02 / (2 * b.n_axial * b.n_radial));
  std::printf("soft step-out / printed eq 4 (below saturation) = %.4f (1/(2 n_a n_r) = %.4f)\n", so / printed,
              1 / (2 * b.n_axial * b.n_radial));
}

TEST(SoftStepOut, SaturatedMagnetisationMinimisesTheEnergyAlongTheInternalField) {
  const SoftBody b = body();
  const double ka = 1 / b.susceptibility + b.n_axial, kr = 1 / b.susceptibility + b.n_radial;
  const double ms = b.saturation_magnetization;
  for (double h : {0.6 * softSaturatedFieldLimit(b), 1.5 * softSaturatedFieldLimit(b), 10 * softSaturatedFieldLimit(b)}) {
    for (double a : {0.05, 0.4, kPi / 4, 1.2, 1.55, 2.5}) {
      const auto m = softMagnetization(b, h, a);
      const double hx = h * std::cos(a), hy = h * std::sin(a);
      if (h > softSaturatedFieldLimit(b)) {
        ASSERT_TRUE(m.saturated) << h << " " << a;
      }
      if (m.saturated) {
        EXPECT_NEAR(std::hypot(m.axial, m.radial), ms, 1e-12 * ms);
        // Internal field h - N M along M, and strong enough to hold M at M_s (chi |h_in| >= M_s).
        const double ix = hx - b.n_axial * m.axial, iy = hy - b.n_radial * m.radial;
        EXPECT_NEAR(ix * m.radial - iy * m.axial, 0.0, 1e-9 * h * ms) << h << " " << a;
        EXPECT_GE((ix * m.axial + iy * m.radial) / ms, ms / b.susceptibility * (1 - 1e-9));
      } else {
        EXPECT_LE(std::hypot(m.axial, m.radial), ms);
        EXPECT_NEAR(m.axial, hx / ka, 1e-12 * ms);
        EXPECT_NEAR(m.radial, hy / kr, 1e-12 * ms);
      }
      // Energy minimum over the ball |M| <= M_s, by a dense polar scan.
      auto energy = [&](double mx, double my) {
        return 0.5 * (ka * mx * mx + kr * my * my) - mx * hx - my * hy;
      };
      const double e0 = energy(m.axial, m.radial);
      double e_min = 1e300;
      for (int i = 1; i <= 40; ++i)
        for (int j = 0; j < 720; ++j) {
          const double r = ms * i / 40, p = 2 * kPi * j / 720;
          e_min = std::min(e_min, energy(r * std::cos(p), r * std::sin(p)));
        }
      EXPECT_LE(e0, e_min + 1e-12 * ms * h) << h << " " << a;
      EXPECT_GT(e0, e_min - 1e-2 * ms * h) << h << " " << a;  // and the scan comes close to it
      EXPECT_NEAR(softMagneticTorque(b, h, a), crossTorque(b, h, a), 1e-9 * kMu0 * b.volume * ms * h);
    }
  }
}

TEST(SoftStepOut, SaturatedStepOutIsTheSecondLineOfEq4) {
  const SoftBody b = body();
  const double sat = softStepOutRateSaturated(b, kDrag);
  for (double f : {1.0, 1.3, 3.0, 30.0}) {
    const double h = f * softSaturatedFieldLimit(b);
    EXPECT_NEAR(softStepOutRate(b, h, kDrag), sat, 1e-9 * sat) << f;
    EXPECT_NEAR(scanMaxTorque(b, h) / kDrag, sat, 1e-8 * sat) << f;
  }
  // eq 4 with m_sat read as the magnetisation M_s.
  EXPECT_NEAR(sat, kMu0 * (b.n_radial - b.n_axial) * b.volume * std::pow(b.saturation_magnetization, 2) / (2 * kDrag),
              1e-12 * sat);
}

TEST(SoftStepOut, BetweenTheRegimesBelowBothClosedFormsAndRising) {
  const SoftBody b = body();
  const double h_lin = softLinearFieldLimit(b), h_sat = softSaturatedFieldLimit(b);
  double prev = 0;
  for (double h = 0.2 * h_lin; h <= 1.5 * h_sat; h *= 1.15) {
    const double so = softStepOutRate(b, h, kDrag);
    const double bound = std::min(softStepOutRateBelowSaturation(b, h, kDrag), softStepOutRateSaturated(b, kDrag));
    EXPECT_LE(so, bound * (1 + 1e-9)) << h;
    EXPECT_GE(so, prev * (1 - 1e-9)) << h;
    // The partly saturated torque peaks at a kink (where |X h| reaches M_s): the scan only comes within its step.
    EXPECT_GE(so, scanMaxTorque(b, h) / kDrag * (1 - 1e-12)) << h;
    EXPECT_NEAR(so, scanMaxTorque(b, h) / kDrag, 3e-4 * so) << h;
    prev = so;
  }
}

TEST(SoftStepOut, MeanRotationUnderTheBodysOwnTorqueVsIntegration) {
  const SoftBody b = body();
  for (double h : {0.5 * softLinearFieldLimit(b), 0.5 * (softLinearFieldLimit(b) + softSaturatedFieldLimit(b)),
                   2 * softSaturatedFieldLimit(b)}) {
    const double so = softStepOutRate(b, h, kDrag);
    auto f = [&](double a) { return softMagneticTorque(b, h, a) / kDrag; };
    for (double x : {0.9, 1.1, 1.5, 3.0}) {
      const double wh = x * so;
      const double quad = softMeanRotationRate(b, h, kDrag, wh);
      // Above: 40 slip periods of 1000 steps; below: 40 / omega_so to settle (rate >= 0.87 omega_so).
      const double t = x > 1 ? kPi / std::sqrt(wh * wh - so * so) : 0.1 / so;
      const auto m = testing::integrateLag(f, kPi, wh, t / (x > 1 ? 1000 : 400), (x > 1 ? 40 : 400) * t);
      EXPECT_NEAR(m.mean_rate, quad, 2e-6 * so) << h << " x = " << x;
      const double eq5 = meanRotationRate(wh, so);
      const bool partly = h > softLinearFieldLimit(b) && h < softSaturatedFieldLimit(b);
      if (!partly) {
        // Below saturation the profile is sin 2 alpha; at saturation it is sin 2 phi(alpha), and the slip period
        // ∫ d alpha / (omega_h - omega_so sin 2 phi) still equals eq 5's (alpha - phi is a function of sin 2 phi
        // whose derivative term integrates to zero over a period; docs/physics.md): eq 5 is exact in both.
        EXPECT_NEAR(quad, eq5, 1e-8 * so) << h << " x = " << x;
      } else if (x > 1) {
        // Partly saturated: the torque peaks sharply at the onset of saturation and eq 5 with the true step-out
        // overestimates the mean (about 25 % for this body at the middle of the range).
        EXPECT_LT(quad, 0.9 * eq5) << h << " x = " << x;
      }
      std::printf("soft h = %.4g A/m, omega_h = %.2f omega_so: mean %.6f (eq 5 %.6f, %+.3f %%)\n", h, x, quad / so,
                  eq5 / so, 100 * (quad / eq5 - 1));
    }
  }
}

TEST(SoftStepOut, ProfileMeanCloseToStepOutAndFarAbove) {
  // Below saturation eq 5 is exact for the soft profile: the quadrature must resolve the slip period where the
  // integrand peaks sharply (just above step-out) and where the mean is tiny (far above).
  const SoftBody b = body();
  const double h = 0.5 * softLinearFieldLimit(b), so = softStepOutRate(b, h, kDrag);
  for (double x : {1 + 1e-6, 1 + 1e-3, 1.01, 10.0, 1000.0}) {
    const double eq5 = meanRotationRate(x * so, so);
    EXPECT_NEAR(softMeanRotationRate(b, h, kDrag, x * so), eq5, 1e-7 * eq5) << x;
  }
  EXPECT_EQ(softMeanRotationRate(b, h, kDrag, so), so);  // at step-out: locked
  // A generic profile with a root of alpha' locks.
  EXPECT_EQ(profileMeanRotationRate([](double a) { return 2.0 * std::sin(a); }, 2 * kPi, 1.5), 1.5);
}

}  // namespace
}  // namespace rotamag::stepout
