// Closed-loop bench segments: the path/hold format, the cross-track and hold metrics on synthetic flights with
// known answers, the localization error (pose vs interpolated ground truth at the frame time), the table with
// open- and closed-loop rows side by side, and the plant copy with a viscosity the planner does not know.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "rotamag/bench/metrics.h"
#include "rotamag/bench/plant_override.h"
#include "rotamag/bench/report.h"
#include "rotamag/bench/scenario.h"
#include "scenario_test_util.h"

using namespace rotamag;
using namespace rotamag::bench;

namespace {

using rotamag::bench::testing::errorOf;

using rotamag::bench::testing::sampled;

const char* kClosed = R"(
segments:
  - {name: hover, figure: F, duration: 4, velocity: [0, 0, 0]}
  - {name: hold, figure: F, duration: 10, hold: true}
  - name: line
    figure: G
    path:
      - {position_mm: [2, 0, 0], speed_mm_s: 0.2}
  - name: corner
    margin: 2
    path:
      - {position_mm: [1, 0, 0], speed_mm_s: 0.1}
      - {position_mm: [1, 0.5, 0], speed_mm_s: 0.05}
  - {name: after, figure: G, duration: 5, velocity: [1.0e-4, 0, 0], ramp: 1}
)";

}  // namespace

TEST(ClosedLoopScenario, PathsInMillimetresAndDurations) {
  const Scenario sc = parseScenario(kClosed, "s.yaml");
  ASSERT_EQ(sc.segments.size(), 5u);
  EXPECT_TRUE(sc.hasClosedLoop());
  const Segment& hold = sc.segments[1];
  EXPECT_TRUE(hold.closed);
  EXPECT_TRUE(hold.hold);
  EXPECT_DOUBLE_EQ(hold.duration, 10);
  EXPECT_EQ(hold.group(), "F");

  const Segment& line = sc.segments[2];
  EXPECT_TRUE(line.closed);
  EXPECT_FALSE(line.hold);
  ASSERT_EQ(line.path.size(), 1u);
  EXPECT_NEAR((line.path[0].offset - Vec3(2e-3, 0, 0)).norm(), 0, 1e-15);
  EXPECT_DOUBLE_EQ(line.path[0].speed, 2e-4);
  EXPECT_NEAR(line.expected_duration, 10, 1e-12);   // 2 mm / 0.2 mm/s
  EXPECT_NEAR(line.duration, 15, 1e-12);            // + default margin 5 s
  EXPECT_TRUE(line.straightPath());
  EXPECT_NEAR((line.pathDirection() - Vec3::UnitX()).norm(), 0, 1e-15);
  EXPECT_NEAR(line.start, 14, 1e-12);

  const Segment& corner = sc.segments[3];
  EXPECT_NEAR(corner.expected_duration, 10 + 10, 1e-12);  // 1 mm / 0.1 + 0.5 mm / 0.05
  EXPECT_NEAR(corner.duration, 22, 1e-12);
  EXPECT_FALSE(corner.straightPath());
  EXPECT_EQ(corner.group(), "corner");
  // No velocity is commanded in closed loop, and the next open-loop ramp starts from rest.
  EXPECT_EQ(sc.velocityAt(20), Vec3::Zero());
  EXPECT_EQ(sc.finalVelocity(3), Vec3::Zero());
  EXPECT_NEAR(sc.velocityAt(sc.segments[4].start + 0.5).x(), 0.5e-4, 1e-12);
  EXPECT_NEAR(sc.openLoopEnd(), sc.duration(), 1e-12);

  // The duration scale shrinks distances with the durations, so speeds stay.
  const Scenario fast = parseScenario(kClosed, "s.yaml", 0.5);
  EXPECT_NEAR(fast.segments[2].path[0].offset.x(), 1e-3, 1e-15);
  EXPECT_DOUBLE_EQ(fast.segments[2].path[0].speed, 2e-4);
  EXPECT_NEAR(fast.segments[2].duration, 7.5, 1e-12);
  EXPECT_NEAR(fast.segments[1].duration, 5, 1e-12);
}

TEST(ClosedLoopScenario, RejectsMixedOrIncompleteSegments) {
  EXPECT_NE(errorOf("segments:\n  - {duration: 5, hold: true, velocity: [0, 0, 0]}\n").find("one of 'velocity'"), std::string::npos);
  EXPECT_NE(errorOf("segments:\n  - {hold: true}\n").find("needs 'duration'"), std::string::npos);
  EXPECT_NE(errorOf("segments:\n  - {duration: 5, hold: true, ramp: 1}\n").find("open-loop (velocity) segments only"), std::string::npos);
  EXPECT_NE(errorOf("segments:\n  - {path: [{position_mm: [1, 0, 0]}]}\n").find("missing 'speed_mm_s'"), std::string::npos);
  EXPECT_NE(errorOf("segments:\n  - {path: [{position_mm: [1, 0], speed_mm_s: 1}]}\n").find("3 components"), std::string::npos);
  EXPECT_NE(errorOf("segments:\n  - {path: [{position_mm: [1, 0, 0], speed_mm_s: 0}]}\n").find("must be > 0"), std::string::npos);
  EXPECT_NE(errorOf("segments:\n  - {path: [{position_mm: [1, 0, 0], speed_mm_s: 0.1, speed: 1}]}\n").find("unknown key 'speed'"),
            std::string::npos);
  EXPECT_NE(errorOf("segments:\n  - {duration: 5, path: [{position_mm: [1, 0, 0], speed_mm_s: 0.1}]}\n").find("shorter than the path"),
            std::string::npos);
  EXPECT_NE(errorOf("segments:\n  - {duration: 5, velocity: [0, 0, 0], expect: {cross_track_um: 5}}\n").find("closed-loop paths only"),
            std::string::npos);
  EXPECT_NE(errorOf("segments:\n  - {duration: 5, velocity: [0, 0, 0], margin: 1}\n").find("closed-loop paths only"), std::string::npos);
  EXPECT_NE(errorOf("segments:\n  - {duration: 5, hold: false}\n").find("must be true"), std::string::npos);
}

TEST(ClosedLoopMetrics, DistanceToPolyline) {
  const std::vector<Vec3> l = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0)};
  EXPECT_NEAR(distanceToPolyline(Vec3(0.5, 0.2, 0), l), 0.2, 1e-15);
  EXPECT_NEAR(distanceToPolyline(Vec3(-0.3, 0.4, 0), l), 0.5, 1e-15);   // beyond the start: to the end point
  EXPECT_NEAR(distanceToPolyline(Vec3(0.9, 0.1, 0), l), 0.1, 1e-15);    // inside the corner: either leg
  EXPECT_NEAR(distanceToPolyline(Vec3(1.2, 0.5, 0.0), l), 0.2, 1e-15);  // second leg
  EXPECT_NEAR(distanceToPolyline(Vec3(1, 1, 2), {Vec3(1, 1, 0)}), 2, 1e-15);  // a hold point
  EXPECT_TRUE(std::isnan(distanceToPolyline(Vec3::Zero(), {})));
  EXPECT_NEAR((polylineTangentNear(Vec3(1.2, 0.5, 0), l) - Vec3::UnitY()).norm(), 0, 1e-15);
}

TEST(ClosedLoopMetrics, CrossTrackHoldErrorAndSpeedOnSyntheticFlights) {
  const Scenario sc = parseScenario(kClosed, "s.yaml");
  const Segment& hold = sc.segments[1];
  const Segment& line = sc.segments[2];
  const Segment& corner = sc.segments[3];
  const Vec3 p_hold(1e-3, 2e-3, -1e-3);
  // The device: a circle of radius 8 um about the hold point; along the line at 90 % of the commanded speed
  // with a lateral sine of amplitude 15 um (four full periods in the 7 s window, so the least-squares slope of
  // the lateral motion stays below 12 A / (omega T^2) = 1 um/s); on the corner path exactly on the polyline at 0.1 mm/s, then on the second leg.
  const Vec3 line_start = p_hold;
  const Vec3 corner_start = line_start + Vec3(1.8e-3, 0, 0);
  auto p = [&](double t) -> Vec3 {
    if (t < hold.start) return p_hold;
    if (t < line.start) return p_hold + 8e-6 * Vec3(std::cos(t), std::sin(t), 0);
    if (t < corner.start) {
      const double u = std::min(t - line.start, 10.0);
      return line_start + Vec3(0.18e-3 * u, 15e-6 * std::sin(2 * kPi * (t - line.start) / 1.75), 0);
    }
    const double u = t - corner.start;
    if (u < 10) return corner_start + Vec3(1e-4 * u, 0, 0);
    return corner_start + Vec3(1e-3, std::min(5e-5 * (u - 10), 0.5e-3), 0);
  };
  Recording rec;
  rec.ground_truth = sampled(p, 0, sc.duration(), 200);
  GoalSample g_hold;
  g_hold.t = hold.start;
  g_hold.segment = 1;
  g_hold.start = p_hold;
  g_hold.waypoints = {p_hold};
  g_hold.speeds = {0};
  GoalSample g_line;
  g_line.t = line.start;
  g_line.segment = 2;
  g_line.start = line_start;
  g_line.waypoints = {line_start + line.path[0].offset};
  g_line.speeds = {2e-4};
  GoalSample g_corner;
  g_corner.t = corner.start;
  g_corner.segment = 3;
  g_corner.start = corner_start;
  for (const auto& w : corner.path) g_corner.waypoints.push_back(corner_start + w.offset), g_corner.speeds.push_back(w.speed);
  rec.goals = {g_hold, g_line, g_corner};

  const auto m = segmentMetrics(sc, rec);
  ASSERT_EQ(m.size(), 5u);
  EXPECT_EQ(m[0].mode, "open");
  EXPECT_EQ(m[1].mode, "closed");
  EXPECT_EQ(m[1].kind, "hold");
  EXPECT_NEAR(m[1].max_hold_error_um, 8, 1e-6);
  EXPECT_TRUE(std::isnan(m[1].max_cross_track_um));
  EXPECT_NEAR(m[1].commanded_speed, 0, 0);

  EXPECT_EQ(m[2].kind, "path");
  EXPECT_NEAR(m[2].window_start, line.start + 1.5, 1e-12);  // 15-85 % of the 10 s expected
  EXPECT_NEAR(m[2].window_end, line.start + 8.5, 1e-12);
  EXPECT_NEAR(m[2].max_cross_track_um, 15, 0.01);
  EXPECT_NEAR(m[2].commanded_speed, 2e-4, 1e-15);
  EXPECT_NEAR(m[2].achieved.x(), 1.8e-4, 1e-9);
  EXPECT_LT(std::abs(m[2].achieved.y()), 2e-6);
  EXPECT_LT(m[2].direction_error_deg, 1.0);
  EXPECT_NEAR(m[2].commanded_elevation_deg, 0, 1e-12);
  EXPECT_NEAR(m[2].altitude_drift_um, 0, 1e-6);

  // Flown exactly on the polyline: no cross-track; mean speed of the chunks, direction along each leg.
  EXPECT_NEAR(m[3].max_cross_track_um, 0, 1e-6);
  EXPECT_TRUE(std::isnan(m[3].commanded_elevation_deg));
  EXPECT_GT(m[3].achieved_speed, 0.05e-3 * 0.9);
  EXPECT_LT(m[3].achieved_speed, 0.1e-3 * 1.05);
  EXPECT_LT(m[3].direction_error_deg, 10.0);  // only the chunk across the corner is off
}

TEST(ClosedLoopMetrics, MissingGoalIsASkippedRowAndNotAFailure) {
  const Scenario sc = parseScenario(
      "segments:\n  - {name: h, duration: 10, hold: true, expect: {hold_error_um: 1}}\n", "s.yaml");
  Recording rec;
  rec.ground_truth = sampled([](double) { return Vec3::Zero(); }, 0, 10, 100);
  const auto m = segmentMetrics(sc, rec);
  EXPECT_TRUE(m[0].skipped);
  EXPECT_TRUE(m[0].reported);
  EXPECT_FALSE(m[0].pass.has_value());
  EXPECT_TRUE(allPassed(m));
  EXPECT_NE(formatTable(m).find("| h | closed | h | 4.0–10.0 | 0.000 | skipped (no pose) |"), std::string::npos) << formatTable(m);
}

TEST(LocalizationError, UsesTheFrameTimeAndInterpolatesTheGroundTruth) {
  // The device moves at 1 mm/s along x; ground truth at 100 Hz.
  const auto gt = sampled([](double t) { return Vec3(1e-3 * t, 0, 0); }, 0, 10, 100);
  std::vector<PoseSample> poses;
  for (int k = 0; k < 50; ++k) {
    PoseSample p;
    p.frame_t = 1.0 + k * 0.1337;             // between ground-truth samples
    p.t = p.frame_t + 0.1;                     // published 0.1 s later: 100 um further on, must not count
    p.position = Vec3(1e-3 * p.frame_t + 3e-6, -4e-6, 0);   // |error| = 5 um
    poses.push_back(p);
  }
  PoseSample outside;
  outside.frame_t = 12;  // after the recorded ground truth: skipped
  outside.position = Vec3(1, 1, 1);
  poses.push_back(outside);
  const LocalizationError e = localizationError(poses, gt);
  EXPECT_EQ(e.poses, 51);
  EXPECT_EQ(e.matched, 50);
  EXPECT_NEAR(e.rms_um, 5, 1e-6);
  EXPECT_NEAR(e.max_um, 5, 1e-6);
  EXPECT_NEAR((e.bias_um - Vec3(3, -4, 0)).norm(), 0, 1e-6);
  EXPECT_NE(formatLocalization(e).find("RMS 5.0 µm"), std::string::npos) << formatLocalization(e);

  const LocalizationError none = localizationError({}, gt);
  EXPECT_EQ(none.matched, 0);
  EXPECT_TRUE(std::isnan(none.rms_um));
  EXPECT_NE(formatLocalization(none).find("no pose received"), std::string::npos);
}

TEST(Report, OpenAndClosedRowsOfAFigureSideBySide) {
  const Scenario sc = parseScenario(R"(
segments:
  - {name: a, figure: F, duration: 10, velocity: [1.0e-4, 0, 0]}
  - {name: b, duration: 10, velocity: [0, 0, 0]}
  - {name: c, figure: F, duration: 10, hold: true}
  - {name: d, duration: 10, hold: true}
)",
                                    "s.yaml");
  Recording rec;
  rec.ground_truth = sampled([](double t) { return Vec3(t < 10 ? 1e-4 * t : 1e-3, 0, 0); }, 0, 40, 100);
  for (int i : {2, 3}) {
    GoalSample g;
    g.t = sc.segments[static_cast<size_t>(i)].start;
    g.segment = i;
    g.start = Vec3(1e-3, 0, 0);
    g.waypoints = {g.start};
    g.speeds = {0};
    rec.goals.push_back(g);
  }
  const auto m = segmentMetrics(sc, rec);
  EXPECT_EQ(tableOrder(m), (std::vector<size_t>{0, 2, 1, 3}));
  const std::string table = formatTable(m);
  const size_t ra = table.find("| F | open | a |"), rc = table.find("|  | closed | c |"), rb = table.find("| b | open | b |"),
               rd = table.find("| d | closed | d |");
  ASSERT_NE(ra, std::string::npos) << table;
  ASSERT_NE(rc, std::string::npos) << table;
  ASSERT_NE(rb, std::string::npos) << table;
  ASSERT_NE(rd, std::string::npos) << table;
  EXPECT_LT(ra, rc);
  EXPECT_LT(rc, rb);
  EXPECT_LT(rb, rd);
  EXPECT_NE(table.find("max cross-track [µm]"), std::string::npos);
  EXPECT_NE(table.find("| mode |"), std::string::npos);

  RunInfo info;
  info.closed_loop = "flown";
  info.viscosity_scale = 1.15;
  const auto j = summaryJson(sc, info, m);
  EXPECT_EQ(j["segments"][2]["mode"], "closed");
  EXPECT_EQ(j["segments"][2]["group"], "F");
  EXPECT_NEAR(j["segments"][2]["max_hold_error_um"].get<double>(), 0, 1e-6);
  EXPECT_TRUE(j["segments"][0]["max_cross_track_um"].is_null());
  EXPECT_EQ(j["table_order"], nlohmann::json({0, 2, 1, 3}));
  EXPECT_DOUBLE_EQ(j["viscosity_scale"].get<double>(), 1.15);
  EXPECT_TRUE(j["localization"]["rms_um"].is_null());
  EXPECT_NE(formatSummaryMarkdown(sc, info, m).find("viscosity × 1.15"), std::string::npos);
}

TEST(PlantOverride, ScalesViscosityAndMakesPathsAbsolute) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("rotamag_bench_plant_" + std::to_string(::getpid()));
  fs::create_directories(dir / "devices");
  std::ofstream(dir / "coils.yaml") << "x: 1\n";
  std::ofstream(dir / "devices" / "swimmer.yaml") << "x: 1\n";
  const std::string text =
      "fluid:\n  viscosity: 2.5\n  density: 1360\ncoils: coils.yaml\ndevices:\n  - file: devices/swimmer.yaml\n"
      "    initial_position: [0, 0, 0]\nname: swimmer1\nother: /abs/path.yaml\n";
  const YAML::Node out = YAML::Load(scaledPlantConfig(text, dir.string(), 1.15));
  EXPECT_NEAR(out["fluid"]["viscosity"].as<double>(), 2.875, 1e-12);
  EXPECT_DOUBLE_EQ(out["fluid"]["density"].as<double>(), 1360);
  EXPECT_EQ(out["coils"].as<std::string>(), (dir / "coils.yaml").string());
  EXPECT_EQ(out["devices"][0]["file"].as<std::string>(), (dir / "devices" / "swimmer.yaml").string());
  EXPECT_EQ(out["devices"][0]["initial_position"][2].as<double>(), 0);
  EXPECT_EQ(out["name"].as<std::string>(), "swimmer1");        // not a file there: untouched
  EXPECT_EQ(out["other"].as<std::string>(), "/abs/path.yaml");  // already absolute

  // Written copy: same numbers, with a header comment.
  std::ofstream(dir / "plant.yaml") << text;
  writeScaledPlantConfig((dir / "plant.yaml").string(), (dir / "copy.yaml").string(), 0.5);
  EXPECT_NEAR(YAML::LoadFile((dir / "copy.yaml").string())["fluid"]["viscosity"].as<double>(), 1.25, 1e-12);

  EXPECT_THROW(scaledPlantConfig("fluid: {density: 1}\n", dir.string(), 1.1), PlantOverrideError);
  EXPECT_THROW(scaledPlantConfig(text, dir.string(), 0), PlantOverrideError);
  fs::remove_all(dir);
}
