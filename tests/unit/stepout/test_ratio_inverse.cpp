// Inverse of seed ch.3 eqs 5-7: field rates for a requested rotation (or forward-velocity) ratio round-trip
// through rotationRatio on both branches and in both orders; requests outside [1, R_max] are refused with the
// reason and the nearest feasible ratio.
#include <gtest/gtest.h>

#include <cmath>

#include "rotamag/stepout/distance_per_revolution.h"
#include "rotamag/stepout/ratio_inverse.h"
#include "rotamag/stepout/rotation_ratio.h"
#include "rotamag/util/types.h"

namespace rotamag::stepout {
namespace {

const double kHz = 2 * kPi;

TEST(RatioInverse, RoundTripsOnBothBranches) {
  for (double s : {1.05, 1.41, 2.0, 3.0}) {
    const double w1 = 2.75 * kHz, w2 = s * w1;
    const double r_max = maxRotationRatio(s);
    for (double f = 0.0; f <= 1.0; f += 0.05) {
      const double ratio = 1.0 + f * (r_max - 1.0);
      const auto res = fieldRatesForRatio(ratio, w1, w2);
      ASSERT_TRUE(res.feasible) << s << " " << ratio << " " << res.reason;
      EXPECT_TRUE(res.reason.empty());
      // Two rates exactly when the ratio lies between the asymptote and the peak (both bodies stepped out).
      const std::size_t expected = (ratio > s * s && ratio < r_max * (1 - 1e-12)) ? 2u : 1u;
      ASSERT_EQ(res.field_rates.size(), expected) << s << " " << ratio;
      for (double wh : res.field_rates) {
        EXPECT_NEAR(rotationRatio(wh, w1, w2), ratio, 1e-9 * ratio) << s << " " << ratio << " " << wh;
        // The reverse order: same rates, reciprocal ratio.
        const auto rev = fieldRatesForRatio(1.0 / ratio, w2, w1);
        ASSERT_TRUE(rev.feasible);
        ASSERT_EQ(rev.field_rates.size(), res.field_rates.size());
      }
      if (expected == 2) {
        EXPECT_LT(res.field_rates[0], w2 * (1 + 1e-12));  // rising branch: body 2 still synchronous
        EXPECT_GT(res.field_rates[1], w2);                // falling branch: both stepped out
      }
    }
    // Forward: from a field rate to its ratio and back, the rate is among the answers.
    for (double x : {1.2, 0.5 * (1 + s), s, 1.5 * s, 4 * s}) {
      const double wh = x * w1;
      const auto res = fieldRatesForRatio(rotationRatio(wh, w1, w2), w1, w2);
      ASSERT_TRUE(res.feasible);
      double nearest = 1e300;
      for (double r : res.field_rates) nearest = std::min(nearest, std::abs(r - wh));
      EXPECT_LT(nearest, 1e-7 * wh) << s << " x = " << x;
    }
  }
}

TEST(RatioInverse, RatioOneIsTheSlowerStepOut) {
  const auto res = fieldRatesForRatio(1.0, 10.0, 14.0);
  ASSERT_TRUE(res.feasible);
  ASSERT_EQ(res.field_rates.size(), 1u);
  EXPECT_EQ(res.field_rates[0], 10.0);
  // Equal step-outs: only 1.
  EXPECT_TRUE(fieldRatesForRatio(1.0, 10.0, 10.0).feasible);
  EXPECT_FALSE(fieldRatesForRatio(1.1, 10.0, 10.0).feasible);
}

TEST(RatioInverse, OutsideTheRangeSaysWhyAndTheNearestRatio) {
  const double w1 = 2.75 * kHz, w2 = 3.88 * kHz;
  const double r_max = rotationRatioRange(w1, w2).peak_ratio;
  {
    const auto res = fieldRatesForRatio(4.0, w1, w2);
    EXPECT_FALSE(res.feasible);
    EXPECT_TRUE(res.field_rates.empty());
    EXPECT_NEAR(res.nearest_feasible_ratio, r_max, 1e-12);
    EXPECT_NEAR(res.max_ratio, r_max, 1e-12);
    EXPECT_NE(res.reason.find("outside the achievable range"), std::string::npos) << res.reason;
    EXPECT_NE(res.reason.find("eq 6"), std::string::npos) << res.reason;
  }
  {
    const auto res = fieldRatesForRatio(0.8, w1, w2);
    EXPECT_FALSE(res.feasible);
    EXPECT_EQ(res.nearest_feasible_ratio, 1.0);
    EXPECT_NE(res.reason.find("never turns faster"), std::string::npos) << res.reason;
  }
  {  // swapped: body 2 is the slower one, range [1/R_max, 1]
    const auto res = fieldRatesForRatio(1.2, w2, w1);
    EXPECT_FALSE(res.feasible);
    EXPECT_EQ(res.nearest_feasible_ratio, 1.0);
    EXPECT_NEAR(res.min_ratio, 1 / r_max, 1e-12);
  }
}

TEST(RatioInverse, VelocityRatioWithEachDevicesCalibration) {
  // Ch.3 fig. 4-5: N42 (baseline, 2.75 Hz) travels 9.9 % farther per revolution than N52 (3.88 Hz).
  const double w1 = 2.75 * kHz, w2 = 3.88 * kHz, k1 = 1.099e-3, k2 = 1.0e-3;
  for (double v : {0.95, 1.2, 1.5, 2.0, 3.0}) {
    const auto res = fieldRatesForVelocityRatio(v, w1, w2, k1, k2);
    ASSERT_TRUE(res.feasible) << v << " " << res.reason;
    for (double wh : res.field_rates) EXPECT_NEAR(velocityRatio(wh, w1, w2, k1, k2), v, 1e-9 * v);
  }
  // Below step-out the devices' ratio is k2/k1 = 0.91 ("Fig. 4(b) predicts 0.91"): nothing lower is possible.
  const auto low = fieldRatesForVelocityRatio(0.8, w1, w2, k1, k2);
  EXPECT_FALSE(low.feasible);
  EXPECT_NEAR(low.nearest_feasible_ratio, 0.91, 0.001);
  EXPECT_NE(low.reason.find("velocity ratio"), std::string::npos);
}

}  // namespace
}  // namespace rotamag::stepout
