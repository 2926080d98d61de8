// leastSquaresVelocity against lines known exactly and against the closed-form slope of a noisy record.
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "rotamag/util/velocity_fit.h"

using namespace rotamag;

namespace {
using Sample = std::pair<double, Vec3>;
auto timeOf = [](const Sample& s) { return s.first; };
auto positionOf = [](const Sample& s) { return s.second; };
}  // namespace

TEST(VelocityFit, RecoversALineAtEpochSizedTimes) {
  const Vec3 v(0.35e-3, -0.1e-3, 2e-6), p0(1e-3, 2e-3, -3e-3);
  std::vector<Sample> s;
  const double t0 = 1.7e9;  // CLOCK_REALTIME seconds, as stamps are
  for (int k = 0; k < 600; ++k) s.push_back({t0 + k * 0.005, p0 + v * (k * 0.005)});
  const auto fit = leastSquaresVelocity(s.begin(), s.end(), timeOf, positionOf);
  ASSERT_TRUE(fit.has_value());
  EXPECT_LT((*fit - v).norm(), 1e-6 * v.norm());
}

TEST(VelocityFit, NoisyRecordMatchesTheClosedFormSlope) {
  // Slope of y = a t + noise by the textbook formula n Σty − Σt Σy over n Σt² − (Σt)², on small times.
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0, 1e-5);
  std::vector<Sample> s;
  double st = 0, sy = 0, sty = 0, stt = 0;
  for (int k = 0; k < 200; ++k) {
    const double t = 0.01 * k, y = 2e-4 * t + noise(rng);
    s.push_back({t, Vec3(0, y, 0)});
    st += t;
    sy += y;
    sty += t * y;
    stt += t * t;
  }
  const double n = static_cast<double>(s.size());
  const double expected = (n * sty - st * sy) / (n * stt - st * st);
  const auto fit = leastSquaresVelocity(s.begin(), s.end(), timeOf, positionOf);
  ASSERT_TRUE(fit.has_value());
  EXPECT_NEAR(fit->y(), expected, 1e-12);
  EXPECT_EQ(fit->x(), 0.0);
}

TEST(VelocityFit, TooFewOrDegenerateSamplesGiveNothing) {
  std::vector<Sample> two = {{0.0, Vec3::Zero()}, {1.0, Vec3::Ones()}};
  EXPECT_FALSE(leastSquaresVelocity(two.begin(), two.end(), timeOf, positionOf).has_value());
  EXPECT_TRUE(leastSquaresVelocity(two.begin(), two.end(), timeOf, positionOf, 2).has_value());
  std::vector<Sample> same_time(5, {3.0, Vec3::Ones()});
  EXPECT_FALSE(leastSquaresVelocity(same_time.begin(), same_time.end(), timeOf, positionOf).has_value());
}
