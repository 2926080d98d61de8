// A device's distance per revolution and forward-velocity ratios (seed ch.3 fig. 5): the rolling devices at
// 1 Hz (both synchronous) and 7 Hz (both stepped out), against the seed's printed ratios.
#include <gtest/gtest.h>

#include <cmath>

#include "rotamag/stepout/distance_per_revolution.h"
#include "rotamag/stepout/mean_rotation.h"
#include "rotamag/stepout/rotation_ratio.h"
#include "rotamag/util/types.h"

namespace rotamag::stepout {
namespace {

const double kHz = 2 * kPi;

TEST(DistancePerRevolution, CalibrationRoundTrip) {
  // Fig. 5(a): at 1 Hz (synchronous) the N42 device travels 0.88 mm/s, the N52 device 0.68 mm/s.
  const double k42 = distancePerRevolution(0.88e-3, 1 * kHz), k52 = distancePerRevolution(0.68e-3, 1 * kHz);
  EXPECT_NEAR(k42, 0.88e-3, 1e-15);  // m per revolution at one revolution per second
  EXPECT_NEAR(forwardVelocity(meanRotationRate(1 * kHz, 2.75 * kHz), k42), 0.88e-3, 1e-15);
  // Forward-velocity ratio N52 / N42 at 1 Hz is k52 / k42: the seed prints "0.80" measured (0.68 / 0.88 = 0.77).
  EXPECT_NEAR(velocityRatio(1 * kHz, 2.75 * kHz, 3.88 * kHz, k42, k52), 0.68 / 0.88, 1e-12);
}

TEST(DistancePerRevolution, SeedFigure5Predictions) {
  // The N42 device moves 9.9 % farther per revolution (fig. 4): k52 / k42 = 1 / 1.099.
  const double w42 = 2.75 * kHz, w52 = 3.88 * kHz, k42 = 1.099, k52 = 1.0;
  // Below both step-outs: "Fig. 4(b) predicts 0.91".
  EXPECT_NEAR(velocityRatio(1 * kHz, w42, w52, k42, k52), 0.91, 0.001);
  // The forward-velocity ratio's asymptote: "approaches the horizontal asymptote 1.8" (1.99 / 1.099 = 1.81).
  EXPECT_NEAR(k52 / k42 * rotationRatioRange(w42, w52).asymptotic_ratio, 1.8, 0.015);
  // At 7 Hz eq 7 itself gives R = 2.086 and a velocity ratio of 1.90: the seed's "predicts 1.8" is the
  // asymptote read off fig. 4(b), not eq 7 at 7 Hz (measured: 0.55 / 0.32 = 1.7).
  EXPECT_NEAR(rotationRatio(7 * kHz, w42, w52), 2.086, 0.001);
  EXPECT_NEAR(velocityRatio(7 * kHz, w42, w52, k42, k52), 1.898, 0.001);
}

}  // namespace
}  // namespace rotamag::stepout
