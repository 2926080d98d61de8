// Seed ch.3 eqs 2 and 5: the mean rotation rate above step-out, omega_h - sqrt(omega_h^2 - omega_so^2), and the
// slip period, against RK4 integration of the lag dynamics (permanent sin(alpha) and soft sin(2 alpha)); below
// step-out the lag settles at the synchronous lag and the body turns with the field.
#include <gtest/gtest.h>

#include <cmath>

#include "lag_integration.h"
#include "rotamag/stepout/lag_dynamics.h"
#include "rotamag/stepout/mean_rotation.h"
#include "rotamag/util/types.h"

namespace rotamag::stepout {
namespace {

using testing::integrateLag;

const double kStepOut = 2 * kPi * 2.75;  // the N42 rolling device of ch.3 fig. 4 [rad/s]

void checkKind(BodyKind kind) {
  const double p = torquePeriod(kind);
  auto f = [&](double a) { return bodyRotationRate(kind, kStepOut, a); };
  // Above step-out: the range 1.1-3 x step-out, and close to it.
  for (double x : {1.02, 1.1, 1.3, 1.7, 2.0, 2.5, 3.0}) {
    const double wh = x * kStepOut;
    const double t_slip = slipPeriod(kind, wh, kStepOut);
    const auto m = integrateLag(f, p, wh, t_slip / 4000, 60 * t_slip);
    ASSERT_GE(m.slips, 50) << x;
    const double closed = meanRotationRate(wh, kStepOut);
    EXPECT_NEAR(m.mean_rate, closed, 1e-6 * closed) << "x = " << x;
    // The printed form of eq 5 (for reference, same value in exact arithmetic).
    EXPECT_NEAR(closed, wh - wh * std::sqrt(1 - std::pow(kStepOut / wh, 2)), 1e-9 * closed);
  }
  // Below step-out (0.5-0.9 x): lock at the synchronous lag, mean = omega_h.
  for (double x : {0.0, 0.5, 0.7, 0.9, 0.99}) {
    const double wh = x * kStepOut;
    const auto m = integrateLag(f, p, wh, 1e-4, 8.0);
    EXPECT_NEAR(m.mean_rate, wh, 1e-6 * kStepOut) << "x = " << x;
    EXPECT_NEAR(meanRotationRate(wh, kStepOut), wh, 0.0);
    EXPECT_NEAR(m.final_lag, synchronousLag(kind, wh, kStepOut), 1e-6) << "x = " << x;
  }
}

TEST(MeanRotation, PermanentEq5MatchesIntegratedEq2) { checkKind(BodyKind::permanent); }
TEST(MeanRotation, SoftEq5MatchesIntegratedEq2) { checkKind(BodyKind::soft); }

TEST(MeanRotation, ContinuousAtStepOutAndFallsLikeHalfOmegaSoSquaredOverOmegaH) {
  EXPECT_NEAR(meanRotationRate(kStepOut * (1 + 1e-12), kStepOut), kStepOut, 1e-5 * kStepOut);
  const double wh = 1e4 * kStepOut;
  EXPECT_NEAR(meanRotationRate(wh, kStepOut), kStepOut * kStepOut / (2 * wh), 1e-8 * kStepOut / 1e4);
  // Decreasing above step-out (the velocity "rapidly declines").
  double prev = kStepOut;
  for (double x = 1.001; x < 10; x *= 1.01) {
    const double m = meanRotationRate(x * kStepOut, kStepOut);
    EXPECT_LT(m, prev);
    prev = m;
  }
}

TEST(MeanRotation, SlipPeriodVsIntegration) {
  for (BodyKind kind : {BodyKind::permanent, BodyKind::soft}) {
    const double wh = 1.4 * kStepOut;
    const double t_slip = slipPeriod(kind, wh, kStepOut);
    auto f = [&](double a) { return bodyRotationRate(kind, kStepOut, a); };
    const auto m = integrateLag(f, torquePeriod(kind), wh, t_slip / 4000, 30.5 * t_slip);
    // 30.5 periods from alpha = 0: 30 full crossings after the first at t_slip (the first period starts at 0).
    EXPECT_EQ(m.slips, 29);
    EXPECT_NEAR(wh - m.mean_rate, torquePeriod(kind) / t_slip, 1e-7 * wh);
  }
  // The synchronous lag is a stable root of alpha' (eq 2): zero there, restoring on either side.
  for (BodyKind kind : {BodyKind::permanent, BodyKind::soft}) {
    for (double x : {0.1, 0.5, 0.9}) {
      const double wh = x * kStepOut, a = synchronousLag(kind, wh, kStepOut);
      EXPECT_NEAR(lagRate(kind, wh, kStepOut, a), 0.0, 1e-12 * kStepOut);
      EXPECT_GT(lagRate(kind, wh, kStepOut, a - 1e-3), 0.0);
      EXPECT_LT(lagRate(kind, wh, kStepOut, a + 1e-3), 0.0);
    }
  }
  EXPECT_THROW(slipPeriod(BodyKind::permanent, kStepOut, kStepOut), std::invalid_argument);
  EXPECT_THROW(synchronousLag(BodyKind::soft, 1.1 * kStepOut, kStepOut), std::invalid_argument);
}

}  // namespace
}  // namespace rotamag::stepout
