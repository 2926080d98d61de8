// Seed ch.3 eqs 6-7: the rotation ratio R of two bodies vs the ratio of their integrated (eq 2) mean rates, its
// maximum vs a dense scan, its asymptote, the exact eq 6 vs the printed "= 2 s^2", and the seed's figures
// (fig. 2 text, fig. 3 soft swimmer 17.7 / 23.9 Hz, fig. 4 rolling devices 2.75 / 3.88 Hz).
#include <gtest/gtest.h>

#include <cmath>

#include "lag_integration.h"
#include "rotamag/stepout/lag_dynamics.h"
#include "rotamag/stepout/rotation_ratio.h"
#include "rotamag/util/types.h"

namespace rotamag::stepout {
namespace {

const double kHz = 2 * kPi;

TEST(RotationRatio, ClosedFormVsIntegratedMeanRates) {
  const double w1 = 2.75 * kHz, w2 = 3.88 * kHz;  // ch.3 fig. 4
  auto measure = [&](double so, double wh) {
    auto f = [&](double a) { return bodyRotationRate(BodyKind::permanent, so, a); };
    if (wh <= so) return testing::integrateLag(f, 2 * kPi, wh, 1e-4, 10.0).mean_rate;
    const double t = slipPeriod(BodyKind::permanent, wh, so);
    return testing::integrateLag(f, 2 * kPi, wh, t / 4000, 60 * t).mean_rate;
  };
  for (double hz : {1.0, 2.5, 3.0, 3.5, 3.85, 4.5, 7.0, 12.0}) {
    const double wh = hz * kHz;
    const double r_num = measure(w2, wh) / measure(w1, wh);
    EXPECT_NEAR(rotationRatio(wh, w1, w2), r_num, 2e-6 * r_num) << hz << " Hz";
    // The printed eq 7 above both step-outs.
    if (wh > w2) {
      const double eq7 = (1 - std::sqrt(1 - std::pow(w2 / wh, 2))) / (1 - std::sqrt(1 - std::pow(w1 / wh, 2)));
      EXPECT_NEAR(rotationRatio(wh, w1, w2), eq7, 1e-9 * eq7);
    }
  }
}

TEST(RotationRatio, MaximumVsDenseScanAndAsymptote) {
  for (double s : {1.05, 1.35, 1.41, 2.0, 3.0, 4.0}) {
    const double w1 = 10.0, w2 = s * w1;
    double best = 0, best_x = 0;
    for (double x = 0.5; x < 6 * s; x += 1e-5) {
      const double r = rotationRatio(x * w1, w1, w2);
      if (r > best) best = r, best_x = x;
    }
    const auto range = rotationRatioRange(w1, w2);
    // No scanned rate beats the closed-form maximum, and the scan comes within its grid step of it.
    EXPECT_GE(range.peak_ratio, best * (1 - 1e-12)) << s;
    EXPECT_NEAR(range.peak_ratio, best, 1e-4 * best) << s;
    EXPECT_NEAR(range.field_rate_at_peak / w1, best_x, 2e-5) << s;
    EXPECT_NEAR(range.field_rate_at_peak, w2, 0.0);
    // Printed eq 6 left side, and the asymptote s^2 (eq 7) at a very fast field.
    EXPECT_NEAR(range.peak_ratio, 1 / (1 - std::sqrt(1 - 1 / (s * s))), 1e-9 * best);
    EXPECT_NEAR(range.asymptotic_ratio, s * s, 1e-12);
    EXPECT_NEAR(rotationRatio(1e5 * w2, w1, w2), s * s, 1e-6 * s * s);
    // The printed "= 2 s^2" is the large-s approximation: 2 s^2 - R_max -> 1/2.
    EXPECT_GT(2 * s * s - range.peak_ratio, 0.45) << s;
    EXPECT_LT(2 * s * s - range.peak_ratio, 1.0) << s;
    // Swapped order: the reciprocal.
    EXPECT_NEAR(rotationRatioRange(w2, w1).peak_ratio, 1 / range.peak_ratio, 1e-12);
    EXPECT_NEAR(rotationRatio(1.2 * w2, w2, w1), 1 / rotationRatio(1.2 * w2, w1, w2), 1e-12);
  }
  EXPECT_NEAR(2 * 50.0 * 50.0 - maxRotationRatio(50.0), 0.5, 1e-3);
}

TEST(RotationRatio, StepOutRatioForMaxRatioRoundTrip) {
  for (double s : {1.0, 1.001, 1.35, 1.41, 2.0, 3.0, 10.0}) {
    EXPECT_NEAR(stepOutRatioForMaxRatio(maxRotationRatio(s)), s, 1e-9 * s) << s;
  }
  // The seed's s ~ sqrt(R_max / 2) underestimates: for R_max = 8 it gives 2, the exact answer is 8 / sqrt(15).
  EXPECT_NEAR(stepOutRatioForMaxRatio(8.0), 8.0 / std::sqrt(15.0), 1e-12);
  EXPECT_NEAR(maxRotationRatio(8.0 / std::sqrt(15.0)), 8.0, 1e-12);
  EXPECT_LT(maxRotationRatio(std::sqrt(8.0 / 2)), 8.0);
}

TEST(RotationRatio, SeedFigure2Text) {
  // "if the field is rotated at a scaled frequency in [2.5, 3], the ratio of set B (s = 2) and A velocities
  // remains approximately constant near 4, while the ratio of set C (s = 3) and A ... from approximately 12 to 18".
  const double w = 1.0;
  EXPECT_NEAR(rotationRatio(2.5, w, 3 * w), 12.0, 0.05);   // 11.98
  EXPECT_NEAR(rotationRatio(3.0, w, 3 * w), 17.49, 0.01);  // 17.485 ("approximately 18")
  // B/A: 4.79 at 2.5 falling to 4.45 at 3 on its way to the asymptote 4 ("near 4" is loose).
  EXPECT_NEAR(rotationRatio(2.5, w, 2 * w), 4.79, 0.01);
  EXPECT_NEAR(rotationRatio(3.0, w, 2 * w), 4.45, 0.01);
  EXPECT_LT(rotationRatio(3.0, w, 2 * w), rotationRatio(2.5, w, 2 * w));
}

TEST(RotationRatio, SeedFigures3And4) {
  // Fig. 3 (soft swimmer, 2 mT vs 4 mT magnetisation): step-outs 17.7 and 23.9 Hz, s = 1.35, ratio in
  // [1.0, 3.0] for omega_h in [17.7, 23.9] Hz, asymptote 1.35^2 = 1.82.
  {
    const double w1 = 17.7 * kHz, w2 = 23.9 * kHz;
    EXPECT_NEAR(w2 / w1, 1.35, 0.005);
    EXPECT_NEAR(rotationRatio(w1, w1, w2), 1.0, 1e-12);
    EXPECT_NEAR(rotationRatioRange(w1, w2).peak_ratio, 3.0, 0.05);  // 3.05
    EXPECT_NEAR(rotationRatioRange(w1, w2).asymptotic_ratio, 1.82, 0.005);
  }
  // Fig. 4 (rolling N42 / N52 devices at 8 mT): 2.75 and 3.88 Hz, s = 1.41, ratio in [1.0, 3.38], asymptote
  // 1.41^2 = 1.99.
  {
    const double w1 = 2.75 * kHz, w2 = 3.88 * kHz;
    EXPECT_NEAR(w2 / w1, 1.41, 0.005);
    EXPECT_NEAR(rotationRatioRange(w1, w2).peak_ratio, 3.38, 0.02);  // 3.395 from the rounded step-outs
    EXPECT_NEAR(rotationRatioRange(w1, w2).asymptotic_ratio, 1.99, 0.005);
    EXPECT_NEAR(rotationRatio(2.75 * kHz, w1, w2), 1.0, 1e-12);
  }
}

}  // namespace
}  // namespace rotamag::stepout
