// Segment metrics on synthetic ground truth whose answers are known in closed form.
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "rotamag/bench/metrics.h"
#include "scenario_test_util.h"
#include "rotamag/bench/report.h"

using namespace rotamag;
using namespace rotamag::bench;

namespace {

constexpr double kDeg = kPi / 180.0;

using rotamag::bench::testing::sampled;

}  // namespace

TEST(Metrics, SlopeOfAKnownLineIsExact) {
  const Vec3 a(1e-3, -2e-3, 5e-4), b(3.5e-4, -1e-5, 2e-5);
  const auto gt = sampled([&](double t) { return Vec3(a + b * t); }, 0, 20, 100);
  int n = 0;
  const auto slope = leastSquaresSlope(gt, 5, 15, &n);
  ASSERT_TRUE(slope.has_value());
  EXPECT_EQ(n, 1001);
  EXPECT_NEAR((*slope - b).norm(), 0, 1e-15);
  EXPECT_FALSE(leastSquaresSlope(gt, 30, 40).has_value());  // no data there
}

TEST(Metrics, SlopeAveragesOutTheHelixWobble) {
  // A 2 Hz circular wobble of 20 um radius about a line: over whole periods the fit sees only the line.
  const Vec3 b(1e-4, 0, 0);
  const auto gt = sampled(
      [&](double t) { return Vec3(b * t + 20e-6 * Vec3(0, std::cos(4 * kPi * t), std::sin(4 * kPi * t))); }, 0, 10, 200);
  const auto slope = leastSquaresSlope(gt, 0, 10);
  ASSERT_TRUE(slope.has_value());
  // Least-squares slope of A sin(w t) over whole periods, T = 10 s: 12/T^3 * integral (t - T/2) A sin(w t) dt
  // = -12 A / (w T^2); of A cos(w t): 0. Worked out by hand, not by the code under test.
  const double A = 20e-6, w = 4 * kPi, T = 10;
  EXPECT_NEAR(slope->x(), 1e-4, 1e-12);
  EXPECT_NEAR(slope->y(), 0, 1e-9);
  EXPECT_NEAR(slope->z(), -12 * A / (w * T * T), 0.02 * 12 * A / (w * T * T));
  // 0.2 % of the 0.1 mm/s drift: the wobble does not bias the table.
  EXPECT_LT((*slope - b).norm(), 2e-3 * b.norm());
}

TEST(Metrics, DirectionAndElevation) {
  EXPECT_NEAR(angleBetweenDeg(Vec3(1, 0, 0), Vec3(std::cos(30 * kDeg), 0, std::sin(30 * kDeg))), 30, 1e-12);
  EXPECT_NEAR(angleBetweenDeg(Vec3(1, 0, 0), Vec3(-1, 1e-9, 0)), 180, 1e-6);
  EXPECT_NEAR(angleBetweenDeg(Vec3(0, 2, 0), Vec3(0, 0, 5)), 90, 1e-12);
  EXPECT_TRUE(std::isnan(angleBetweenDeg(Vec3::Zero(), Vec3(1, 0, 0))));
  EXPECT_NEAR(elevationDeg(Vec3(1, 1, std::sqrt(2.0))), 45, 1e-12);
  EXPECT_NEAR(elevationDeg(Vec3(0, -1, -std::sqrt(3.0))), -60, 1e-12);
}

TEST(Metrics, ChunkedSpeedOnACircle) {
  // Half a circle of radius 1 mm in 15 s at v = pi r / T, in 10 chunks of half-width h. The least-squares slope
  // of an arc over a chunk is v * 3 (sin x - x cos x) / x^3 with x = omega h (integral of s r sin(omega s)
  // over [-h, h] divided by 2 h^3 / 3), the same for every chunk.
  const double r = 1e-3, T = 15, w = kPi / T, v = r * w;
  const auto gt = sampled([&](double t) { return Vec3(r * std::sin(w * t), r - r * std::cos(w * t), 0); }, 0, T, 1000);
  const double x = w * T / 20;
  const double expected = v * 3 * (std::sin(x) - x * std::cos(x)) / (x * x * x);
  EXPECT_NEAR(chunkedSpeed(gt, 0, T, 1.5), expected, 1e-4 * v);
  EXPECT_LT(expected, v);
  EXPECT_GT(expected, 0.99 * v);
  // A 20 um wobble at 10 rad/s on top barely changes it (a path length would count it as distance).
  const auto wobbly = sampled([&](double t) { return Vec3(Vec3(r * std::sin(w * t), r - r * std::cos(w * t), 0) +
                                                          20e-6 * Vec3(0, 0, std::sin(10 * t))); }, 0, T, 1000);
  EXPECT_NEAR(chunkedSpeed(wobbly, 0, T, 1.5), expected, 0.05 * v);
}

TEST(Metrics, SegmentsOfASyntheticRun) {
  // hover 10 s; 0.1 mm/s at +30 deg (1 s ramp) for 10 s; hover 10 s. The "swimmer" flies 0.12 mm/s at 20 deg
  // (the seed's fig.7a result) during the second segment and sinks 2 um/s while hovering.
  const Scenario sc = parseScenario(R"(
segments:
  - {name: hover, duration: 10, velocity: [0, 0, 0]}
  - {name: up, duration: 10, velocity: {speed: 1.0e-4, elevation_deg: 30}, ramp: 1,
     expect: {speed_error: 0.1, direction_error_deg: 5}}
  - {name: hover2, duration: 10, velocity: [0, 0, 0], expect: {altitude_drift_um: 50}}
)",
                                    "s.yaml");
  const Vec3 v_fly = 1.2e-4 * Vec3(std::cos(20 * kDeg), 0, std::sin(20 * kDeg));
  const double sink = -2e-6;
  auto p = [&](double t) -> Vec3 {
    if (t < 10) return Vec3(0, 0, sink * t);
    const Vec3 p10(0, 0, sink * 10);
    if (t < 20) return p10 + v_fly * (t - 10);
    return p10 + v_fly * 10 + Vec3(0, 0, sink * (t - 20));
  };
  const auto gt = sampled(p, 0, 30, 100);
  const auto m = segmentMetrics(sc, gt);
  ASSERT_EQ(m.size(), 3u);

  EXPECT_EQ(m[0].kind, "hover");
  EXPECT_TRUE(m[0].reported);
  EXPECT_NEAR(m[0].window_start, 4, 1e-12);  // last 60 %
  EXPECT_NEAR(m[0].achieved_speed, 2e-6, 1e-12);
  EXPECT_NEAR(m[0].altitude_drift_um, -20, 1e-6);
  EXPECT_TRUE(std::isnan(m[0].direction_error_deg));
  EXPECT_TRUE(std::isnan(m[0].achieved_elevation_deg));

  EXPECT_EQ(m[1].kind, "steady");
  EXPECT_NEAR(m[1].window_start, 14, 1e-12);
  EXPECT_NEAR(m[1].commanded_speed, 1e-4, 1e-15);
  EXPECT_NEAR(m[1].achieved_speed, 1.2e-4, 1e-12);
  EXPECT_NEAR(m[1].achieved_elevation_deg, 20, 1e-6);
  EXPECT_NEAR(m[1].commanded_elevation_deg, 30, 1e-9);
  EXPECT_NEAR(m[1].direction_error_deg, 10, 1e-6);
  // Commanded climb: 0.05 mm/s for 9 s plus half of it during the 1 s ramp = 475 um; flown: 1.2e-4 sin 20 x 10 s.
  EXPECT_NEAR(m[1].commanded_dz_um, 475, 1e-3);
  EXPECT_NEAR(m[1].measured_dz_um, 1.2e-4 * std::sin(20 * kDeg) * 10 * 1e6, 1e-6);
  ASSERT_TRUE(m[1].pass.has_value());
  EXPECT_FALSE(*m[1].pass);  // 20 % speed error, 10 deg direction error
  EXPECT_NE(m[1].failure.find("speed error"), std::string::npos);
  EXPECT_NE(m[1].failure.find("direction error"), std::string::npos);

  ASSERT_TRUE(m[2].pass.has_value());
  EXPECT_TRUE(*m[2].pass);  // 20 um drift < 50 um
  EXPECT_FALSE(allPassed(m));

  const auto j = summaryJson(sc, RunInfo{}, m);
  ASSERT_EQ(j["segments"].size(), 3u);
  EXPECT_NEAR(j["segments"][1]["achieved_speed"].get<double>(), 1.2e-4, 1e-12);
  EXPECT_TRUE(j["segments"][0]["direction_error_deg"].is_null());
  EXPECT_FALSE(j["all_passed"].get<bool>());

  const std::string table = formatTable(m);
  EXPECT_NE(table.find("| up | open | up | 14.0–20.0 | 0.100 | 0.120 | +30.0 | +20.0 | 10.0 |"), std::string::npos) << table;
  EXPECT_NE(table.find("FAIL"), std::string::npos);
}

TEST(Metrics, RampOnlySegmentIsNotReported) {
  const Scenario sc = parseScenario("segments:\n  - {name: r, duration: 5, velocity: [1.0e-4, 0, 0], ramp: 5}\n", "s");
  const auto gt = sampled([](double t) { return Vec3(1e-5 * t * t, 0, 0); }, 0, 5, 100);
  const auto m = segmentMetrics(sc, gt);
  EXPECT_FALSE(m[0].reported);
  EXPECT_EQ(formatTable(m).find("| r |"), std::string::npos);
  EXPECT_TRUE(tableOrder(m).empty());
}

TEST(Recording, CsvRoundTrip) {
  Recording rec;
  rec.commands.push_back({1.25, 3, Vec3(1e-4, -2e-5, 3.5e-4)});
  GroundTruthSample g;
  g.t = 0.005;
  g.sim_time = 12.5;
  g.position = Vec3(1.23456789e-3, -4e-6, 7e-9);
  g.velocity = Vec3(1e-4, 0, -2e-6);
  g.orientation = Quat(Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized()));
  g.angular_velocity = Vec3(0, 0, 10);
  rec.ground_truth = {g};
  PlannerSample p;
  p.t = 2;
  p.mode = 1;
  p.axis = Vec3(0.5, 0, std::sqrt(0.75));
  p.omega = 12.5;
  p.omega_unlimited = 13;
  p.step_out_limited = true;
  rec.planner = {p};
  CoilSample c;
  c.t = 3;
  c.current = {1, -2, 3.5};
  c.voltage = {4, 5, 6};
  c.field = Vec3(1e-3, 0, -1e-3);
  c.fault_flags = 5;
  rec.coil = {c};
  DriveSample d;
  d.t = 4;
  d.mode = 2;
  d.angular_velocity = 9;
  d.limit_scale = 0.5;
  d.rejected_setpoints = 7;
  rec.drive = {d};
  PoseSample ps;
  ps.t = 5.5;
  ps.frame_t = 5.45;
  ps.latency = 0.02;
  ps.track_id = 4;
  ps.position = Vec3(1e-3, -2e-3, 3e-4);
  ps.confidence = 0.9;
  rec.poses = {ps};
  GoalSample gs;
  gs.t = 6;
  gs.segment = 2;
  gs.start = Vec3(1e-3, 0, 0);
  gs.waypoints = {Vec3(2e-3, 0, 0), Vec3(2e-3, 1e-3, 0)};
  gs.speeds = {2e-4, 1e-4};
  GoalSample hold;
  hold.t = 9;
  hold.segment = 3;
  hold.start = Vec3(5e-4, 0, 0);
  hold.waypoints = {hold.start};
  hold.speeds = {0};
  rec.goals = {gs, hold};

  const std::string dir = (std::filesystem::temp_directory_path() / ("rotamag_bench_csv_" + std::to_string(::getpid()))).string();
  EXPECT_EQ(writeCsv(rec, dir).size(), 7u);
  const Recording back = readCsv(dir);
  ASSERT_EQ(back.commands.size(), 1u);
  EXPECT_EQ(back.commands[0].segment, 3);
  EXPECT_NEAR((back.commands[0].velocity - rec.commands[0].velocity).norm(), 0, 1e-12);
  ASSERT_EQ(back.ground_truth.size(), 1u);
  EXPECT_NEAR((back.ground_truth[0].position - g.position).norm(), 0, 1e-11);
  EXPECT_NEAR(back.ground_truth[0].orientation.angularDistance(g.orientation), 0, 1e-7);
  EXPECT_DOUBLE_EQ(back.ground_truth[0].sim_time, 12.5);
  ASSERT_EQ(back.planner.size(), 1u);
  EXPECT_TRUE(back.planner[0].step_out_limited);
  EXPECT_DOUBLE_EQ(back.planner[0].omega_unlimited, 13);
  ASSERT_EQ(back.coil.size(), 1u);
  EXPECT_EQ(back.coil[0].fault_flags, 5u);
  EXPECT_DOUBLE_EQ(back.coil[0].current[2], 3.5);
  ASSERT_EQ(back.drive.size(), 1u);
  EXPECT_EQ(back.drive[0].rejected_setpoints, 7u);
  EXPECT_DOUBLE_EQ(back.drive[0].limit_scale, 0.5);
  ASSERT_EQ(back.poses.size(), 1u);
  EXPECT_DOUBLE_EQ(back.poses[0].frame_t, 5.45);
  EXPECT_EQ(back.poses[0].track_id, 4u);
  EXPECT_NEAR((back.poses[0].position - ps.position).norm(), 0, 1e-12);
  ASSERT_EQ(back.goals.size(), 2u);
  EXPECT_EQ(back.goals[0].segment, 2);
  ASSERT_EQ(back.goals[0].waypoints.size(), 2u);
  EXPECT_NEAR((back.goals[0].start - gs.start).norm(), 0, 1e-12);
  EXPECT_NEAR((back.goals[0].waypoints[1] - gs.waypoints[1]).norm(), 0, 1e-12);
  EXPECT_DOUBLE_EQ(back.goals[0].speeds[1], 1e-4);
  EXPECT_EQ(back.goals[1].segment, 3);
  EXPECT_EQ(back.goals[1].waypoints.size(), 1u);
  std::filesystem::remove_all(dir);
}
