// The magnet bench's scenario format (deploy/scenarios/ch4.yaml): the shipped file loads with the rows the bench
// reports, and bad input is rejected naming the key, changing nothing.
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "rotamag/bench/compose.h"
#include "rotamag/bench/magnet_scenario.h"

using namespace rotamag;
using namespace rotamag::bench;

namespace {

const std::string kHeader = "name: t\ndevice: sphere1\nsegments:\n";

std::string oneSegment(const std::string& task, const std::string& extra = "") {
  return kHeader + "  - name: s\n    duration: 10\n    task: " + task + "\n" + extra;
}

// Expects a MagnetScenarioError whose message contains `needle`.
void expectRejected(const std::string& yaml, const std::string& needle) {
  try {
    parseMagnetScenario(yaml, "test.yaml");
    FAIL() << "accepted:\n" << yaml;
  } catch (const MagnetScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << "message: " << e.what() << "\nexpected: " << needle;
  }
}

}  // namespace

TEST(MagnetScenario, ShippedCh4Loads) {
  const MagnetScenario sc = loadMagnetScenario(std::string(ROTAMAG_BENCH_SOURCE_DIR) + "/deploy/scenarios/ch4.yaml");
  EXPECT_EQ(sc.device_id, "sphere1");
  ASSERT_GE(sc.segments.size(), 8u);
  // The capsule rows name what they need (another plant runs them).
  EXPECT_EQ(sc.segments[0].requires_.device, "capsule1");
  EXPECT_EQ(sc.segments[0].requires_.plant_key, "lumen");
  // Every row's bound against another row names a row that exists; every window lies inside its segment.
  int rows = 0;
  bool fixed_axis = false, detour = false, law = false;
  for (const auto& s : sc.segments) {
    EXPECT_GT(s.duration, 0) << s.name;
    for (const auto& r : s.rows) {
      ++rows;
      EXPECT_LE(r.to, s.duration + 1e-9) << r.name;
      if (!r.expect.speed_vs.empty()) EXPECT_NE(sc.findRow(r.expect.speed_vs), nullptr);
      if (!r.expect.attraction_vs.empty()) EXPECT_NE(sc.findRow(r.expect.attraction_vs), nullptr);
    }
    if (s.task.placement == MagnetPlacementKind::kFixedAxis) {
      fixed_axis = true;
      EXPECT_NEAR(s.task.distance, 0.150, 1e-12);  // fig.8: |p| = 150 mm
      EXPECT_NEAR(s.task.actuator_axis.x(), -std::sqrt(0.5), 1e-12);  // [-0.71, 0, 0.71] made unit
      EXPECT_GE(s.task.path.size(), 2u);
    }
    if (s.task.trajectory.size() == 6) {
      detour = true;
      EXPECT_NEAR(s.task.trajectory[1].speed, 3.16e-3, 1e-12);  // the seed's 3.16 and 9.47 mm/s
      EXPECT_NEAR(s.task.trajectory[2].speed, 9.47e-3, 1e-12);
      EXPECT_NEAR(s.task.trajectory[2].offset.z() - s.task.trajectory[1].offset.z(), 0.060, 1e-12);
    }
    law = law || s.task.profile == MagnetSpinProfile::kLateralLaw;
  }
  EXPECT_TRUE(fixed_axis && detour && law);
  EXPECT_GE(rows, 9);
  // Segments follow one another.
  for (std::size_t i = 1; i < sc.segments.size(); ++i) EXPECT_DOUBLE_EQ(sc.segments[i].start, sc.segments[i - 1].end());
}

TEST(MagnetScenario, TaskPositionsAreMillimetresFromTheDeviceStart) {
  const MagnetScenario sc = parseMagnetScenario(
      oneSegment("{placement: trajectory, field_axis: [0, 2, 0], trajectory: [{position_mm: [-10, 0, 150]}, "
                 "{position_mm: [20, 0, 150], speed_mm_s: 3.16}], spin_rate: 0.5}",
                 "    rows: [{name: r1, window: [1, 9], expect: {axis_error_deg: 0.5}}]\n"));
  ASSERT_EQ(sc.segments.size(), 1u);
  const auto& t = sc.segments[0].task;
  EXPECT_EQ(t.placement, MagnetPlacementKind::kTrajectory);
  EXPECT_NEAR((t.field_axis - Vec3(0, 1, 0)).norm(), 0, 1e-15);  // made unit
  ASSERT_EQ(t.trajectory.size(), 2u);
  EXPECT_NEAR((t.trajectory[0].offset - Vec3(-0.010, 0, 0.150)).norm(), 0, 1e-15);
  EXPECT_NEAR(t.trajectory[1].speed, 3.16e-3, 1e-15);
  ASSERT_EQ(sc.segments[0].rows.size(), 1u);
  EXPECT_DOUBLE_EQ(*sc.segments[0].rows[0].expect.axis_error_deg, 0.5);
  EXPECT_EQ(t.profile, MagnetSpinProfile::kConstant);
}

TEST(MagnetScenario, BadInputIsRejectedNamingTheKey) {
  const std::string rel = "{placement: relative, direction: [1, 0, 0], offset_mm: [0, 0, -150], spin_rate: 1}";
  expectRejected(oneSegment("{placement: relative, direction: [1, 0, 0], offset_mm: [0, 0, -150], spin_rate: 1, speed: 3}"),
                 "task.speed: unknown key");
  expectRejected(oneSegment("{placement: sideways, direction: [1, 0, 0], spin_rate: 1}"), "unknown placement 'sideways'");
  expectRejected(oneSegment("{placement: relative, direction: [1, 0, 0], spin_rate: 1}"), "offset_mm");
  expectRejected(oneSegment("{placement: relative, offset_mm: [0, 0, -150], spin_rate: 1}"), "give a field_axis, a direction or a path_mm");
  expectRejected(oneSegment("{placement: relative, direction: [0, 0, 0], offset_mm: [0, 0, -150], spin_rate: 1}"),
                 "direction: must not be the zero vector");
  expectRejected(oneSegment("{placement: relative, direction: [1, 0, 0], offset_mm: [0, 0, -150]}"), "spin_rate");
  expectRejected(oneSegment("{placement: relative, direction: [1, 0, 0], offset_mm: [0, 0, -150], spin_rate: -1}"), "spin_rate");
  expectRejected(oneSegment("{placement: relative, direction: [1, 0, 0], offset_mm: [0, 0, -150], spin_rate: 1, profile: wobble}"),
                 "unknown profile 'wobble'");
  expectRejected(oneSegment("{placement: trajectory, direction: [1, 0, 0], trajectory: [{position_mm: [0, 0, 150]}, "
                            "{position_mm: [10, 0, 150], speed_mm_s: 0}], spin_rate: 1}"),
                 "trajectory[1].speed_mm_s");
  expectRejected(oneSegment("{placement: trajectory, direction: [1, 0, 0], offset_mm: [0, 0, -150], trajectory: "
                            "[{position_mm: [0, 0, 150]}], spin_rate: 1}"),
                 "offset_mm: only for placement relative");
  expectRejected(oneSegment("{placement: fixed_axis, direction: [1, 0, 0], actuator_axis: [0, 0, 1], spin_rate: 1}"), "distance_mm");
  expectRejected(oneSegment("{placement: fixed_axis, direction: [1, 0, 0], distance_mm: 150, spin_rate: 1}"), "actuator_axis");
  expectRejected(oneSegment("{placement: relative, path_mm: [[0, 0, 0]], offset_mm: [0, 0, -150], spin_rate: 1}"), "path_mm");
  // Rows: a window outside the segment, a duplicate name, a bound against a row that does not exist.
  expectRejected(oneSegment(rel, "    rows: [{name: r, window: [2, 12]}]\n"), "rows[0].window");
  expectRejected(oneSegment(rel, "    rows: [{name: r, window: [5, 2]}]\n"), "rows[0].window");
  expectRejected(oneSegment(rel, "    rows: [{name: r, window: [1, 2]}, {name: r, window: [2, 3]}]\n"), "named twice");
  expectRejected(oneSegment(rel, "    rows: [{name: r, window: [1, 2], expect: {speed_vs: nobody}}]\n"), "no row named 'nobody'");
  expectRejected(oneSegment(rel, "    rows: [{name: r, window: [1, 2], expect: {speed_tolerance: 0.2}}]\n"), "needs speed_vs");
  expectRejected(oneSegment(rel, "    rows: [{name: r, window: [1, 2], expect: {axis_err: 1}}]\n"), "expect.axis_err: unknown key");
  // Segments: task and cancel together, neither, no duration, unknown top-level key, YAML syntax.
  expectRejected(kHeader + "  - {name: s, duration: 3, cancel: true, task: " + rel + "}\n", "either a task or cancel");
  expectRejected(kHeader + "  - {name: s, duration: 3}\n", "either a task or cancel");
  expectRejected(kHeader + "  - {name: s, task: " + rel + "}\n", "duration");
  expectRejected("name: t\nrate_hz: 20\nsegments:\n  - {name: s, duration: 3, cancel: true}\n", "rate_hz: unknown key");
  expectRejected("name: t\nsegments: [\n", "test.yaml");
  expectRejected("name: t\nsegments: []\n", "segments");
}

TEST(MagnetScenario, SegmentAtFollowsTheTimeline) {
  const MagnetScenario sc = parseMagnetScenario(kHeader + "  - {name: a, duration: 3, cancel: true}\n  - {name: b, duration: 2, cancel: true}\n");
  EXPECT_EQ(sc.segmentAt(0.0), 0);
  EXPECT_EQ(sc.segmentAt(2.999), 0);
  EXPECT_EQ(sc.segmentAt(3.0), 1);
  EXPECT_EQ(sc.segmentAt(99), 1);
  EXPECT_DOUBLE_EQ(sc.duration(), 5.0);
}

// deploy/bench_magnet.compose.yaml: the magnet rig's topology, the localization optional, the job last.
TEST(MagnetScenario, ShippedMagnetComposeFileIsValid) {
  const std::map<std::string, std::string> vars = {{"ROTAMAG_BIN", "/opt/bin"}, {"ROTAMAG_OUT", "/out"},
                                                   {"ROTAMAG_DOMAIN_ID", "7"}, {"ROTAMAG_CONFIG", "/cfg"},
                                                   {"ROTAMAG_SOURCE", "/src"},
                                                   {"ROTAMAG_PLANT_CONFIG", "/cfg/plant_magnet.yaml"},
                                                   // rotamag-bench's default for --rig magnet (--scenario)
                                                   {"ROTAMAG_SCENARIO", "/src/deploy/scenarios/ch4.yaml"}};
  const auto c = loadCompose(std::string(ROTAMAG_BENCH_SOURCE_DIR) + "/deploy/bench_magnet.compose.yaml", vars);
  EXPECT_EQ(startOrder(c), (std::vector<std::string>{"plant", "motor-drive", "localization", "field-planner", "scenario"}));
  EXPECT_EQ(c.find("plant")->command[2], "/cfg/plant_magnet.yaml");
  EXPECT_EQ(c.find("field-planner")->command[2], "/cfg/planner_magnet.yaml");
  // Off unless ROTAMAG_MAGNET_LOCALIZATION names the rig's localization file (the compose file says why).
  EXPECT_EQ(c.find("localization")->command[2], "/cfg/none");
  EXPECT_TRUE(c.find("localization")->optional);
  const auto& job = *c.find("scenario");
  EXPECT_TRUE(job.job);
  EXPECT_EQ(job.command[0], "/opt/bin/rotamag-magnet-scenario");
  EXPECT_EQ(job.command[2], "/src/deploy/scenarios/ch4.yaml");
  EXPECT_EQ(job.command[4], "/cfg/plant_magnet.yaml");
}
