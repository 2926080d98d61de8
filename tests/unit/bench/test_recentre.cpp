// Closed-loop `recentre` segments: a straight flight back to a point given relative to the scenario's start
// position (so that the open loop's drift is not carried from one figure into the next). Parsing: units,
// one kind per segment, a required duration, no bounds, not in the table; and the shipped ch2 scenario's
// re-centres stay slow enough for a descent (free sinking is 0.43 mm/s in the planner's model).
#include <string>

#include <gtest/gtest.h>

#include "rotamag/bench/scenario.h"
#include "scenario_test_util.h"

using namespace rotamag;
using namespace rotamag::bench;

namespace {

using rotamag::bench::testing::errorOf;

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

const char* kRecentre = R"(
segments:
  - {name: hover, figure: H, duration: 4, velocity: [0, 0, 0]}
  - name: back
    recentre: {position_mm: [-5, 0.5, 2], speed_mm_s: 0.2}
    duration: 30
  - {name: hold, figure: H, duration: 10, hold: true}
)";

}  // namespace

TEST(Recentre, ParsesPointInMillimetresAndItsDuration) {
  const Scenario sc = parseScenario(kRecentre, "s.yaml");
  ASSERT_EQ(sc.segments.size(), 3u);
  const Segment& r = sc.segments[1];
  EXPECT_TRUE(r.recentre);
  EXPECT_TRUE(r.closed);
  EXPECT_FALSE(r.hold);
  ASSERT_EQ(r.path.size(), 1u);
  EXPECT_NEAR((r.path[0].offset - Vec3(-5e-3, 0.5e-3, 2e-3)).norm(), 0, 1e-15);
  EXPECT_NEAR(r.path[0].speed, 0.2e-3, 1e-15);
  EXPECT_NEAR(r.pathSpeed(), 0.2e-3, 1e-15);
  EXPECT_DOUBLE_EQ(r.duration, 30);        // as given: no margin added, no expected duration
  EXPECT_DOUBLE_EQ(r.start, 4);
  EXPECT_DOUBLE_EQ(sc.segments[2].start, 34);
  EXPECT_FALSE(r.report);                  // not a figure: not in the table
  EXPECT_FALSE(r.expect.cross_track_um || r.expect.hold_error_um || r.expect.speed_error);
  EXPECT_TRUE(sc.hasClosedLoop());
  // No velocity command is sent in it (the planner follows the goal).
  EXPECT_NEAR(sc.velocityAt(10).norm(), 0, 1e-18);
  // The other segments are unchanged by it.
  EXPECT_FALSE(sc.segments[2].recentre);
  EXPECT_TRUE(sc.segments[2].hold);
  EXPECT_FALSE(sc.segments[0].closed);
}

// Issue 8 removed the descent cap (the planner reverses the spin through zero): the old key is an error now,
// naming it, so a scenario that still relies on it is not silently flown faster.
TEST(Recentre, DescentCapKeyIsGone) {
  EXPECT_TRUE(contains(
      errorOf("segments:\n  - {duration: 20, recentre: {position_mm: [0, 0, 0], speed_mm_s: 0.2, max_descent_mm_s: 0.05}}\n"),
      "max_descent_mm_s"));
}

TEST(Recentre, DurationScaleShortensTimeAndDistance) {
  const Scenario sc = parseScenario(kRecentre, "s.yaml", 0.5);
  const Segment& r = sc.segments[1];
  EXPECT_NEAR(r.duration, 15, 1e-12);
  EXPECT_NEAR((r.path[0].offset - Vec3(-2.5e-3, 0.25e-3, 1e-3)).norm(), 0, 1e-15);  // the figures shrink too
  EXPECT_NEAR(r.path[0].speed, 0.2e-3, 1e-15);                                      // speeds do not
}

TEST(Recentre, ReportCanBeAskedFor) {
  const Scenario sc = parseScenario(
      "segments:\n  - {duration: 20, report: true, recentre: {position_mm: [0, 0, 0], speed_mm_s: 0.1}}\n", "s.yaml");
  EXPECT_TRUE(sc.segments[0].report);
}

TEST(Recentre, IsExclusiveWithTheOtherKinds) {
  const std::string point = "recentre: {position_mm: [0, 0, 0], speed_mm_s: 0.2}";
  for (const std::string other : {"velocity: [0, 0, 0]", "hold: true", "path: [{position_mm: [1, 0, 0], speed_mm_s: 0.2}]"}) {
    const std::string e = errorOf("segments:\n  - {duration: 20, " + point + ", " + other + "}\n");
    EXPECT_TRUE(contains(e, "give one of")) << other << ": " << e;
    EXPECT_TRUE(contains(e, "'recentre'")) << e;
    EXPECT_TRUE(contains(e, "segments[0]")) << e;
  }
  // Alone it parses.
  EXPECT_EQ(errorOf("segments:\n  - {duration: 20, " + point + "}\n"), "");
}

TEST(Recentre, NeedsADuration) {
  const std::string e = errorOf("segments:\n  - {recentre: {position_mm: [0, 0, 0], speed_mm_s: 0.2}}\n");
  EXPECT_TRUE(contains(e, "needs 'duration'")) << e;
  EXPECT_TRUE(contains(e, "segments[0]")) << e;
  // A path's margin does not stand in for it either.
  const std::string m = errorOf("segments:\n  - {duration: 20, margin: 3, recentre: {position_mm: [0, 0, 0], speed_mm_s: 0.2}}\n");
  EXPECT_TRUE(contains(m, "segments[0].margin")) << m;
}

TEST(Recentre, HasNoExpect) {
  for (const std::string bound : {"{cross_track_um: 100}", "{hold_error_um: 50}", "{speed_error: 0.1}"}) {
    const std::string e = errorOf("segments:\n  - {duration: 20, recentre: {position_mm: [0, 0, 0], speed_mm_s: 0.2}, expect: " +
                                  bound + "}\n");
    EXPECT_TRUE(contains(e, "segments[0].expect")) << bound << ": " << e;
    EXPECT_TRUE(contains(e, "no bounds")) << e;
  }
}

TEST(Recentre, PointFormatIsChecked) {
  // A list (the path form) is not a recentre point.
  EXPECT_TRUE(contains(errorOf("segments:\n  - {duration: 20, recentre: [{position_mm: [0, 0, 0], speed_mm_s: 0.2}]}\n"),
                       "must be {position_mm"));
  EXPECT_TRUE(contains(errorOf("segments:\n  - {duration: 20, recentre: {position_mm: [0, 0], speed_mm_s: 0.2}}\n"),
                       "3 components"));
  EXPECT_TRUE(contains(errorOf("segments:\n  - {duration: 20, recentre: {position_mm: [0, 0, 0]}}\n"), "missing 'speed_mm_s'"));
  EXPECT_TRUE(contains(errorOf("segments:\n  - {duration: 20, recentre: {position_mm: [0, 0, 0], speed_mm_s: 0}}\n"),
                       "speed_mm_s"));
  EXPECT_TRUE(contains(errorOf("segments:\n  - {duration: 20, recentre: {position: [0, 0, 0], speed_mm_s: 0.2}}\n"),
                       "unknown key 'position'"));
  // Open-loop shaping does not apply to it.
  EXPECT_TRUE(contains(errorOf("segments:\n  - {duration: 20, ramp: 2, recentre: {position_mm: [0, 0, 0], speed_mm_s: 0.2}}\n"),
                       "open-loop"));
}

TEST(Recentre, ShippedCh2ReCentresSlowlyAndBeforeEachFigure) {
  const Scenario sc = loadScenario(std::string(ROTAMAG_BENCH_SOURCE_DIR) + "/deploy/scenarios/ch2.yaml");
  int recentres = 0;
  bool before_closed = false;
  for (size_t i = 0; i < sc.segments.size(); ++i) {
    const Segment& s = sc.segments[i];
    if (!s.recentre) continue;
    ++recentres;
    // A re-centre is often a descent (the open loop drifts mostly vertically): well below free sinking
    // (d11 W = 0.43 mm/s for swimmer1 in the planner's model), where Omega -> 0 and the axis would flip.
    EXPECT_LE(s.pathSpeed(), 0.25e-3) << s.name;
    // Long enough to arrive from a few mm away at that speed and settle.
    EXPECT_GE(s.duration, 3e-3 / s.pathSpeed() + 8) << s.name;
    EXPECT_FALSE(s.report) << s.name;
    ASSERT_LT(i + 1, sc.segments.size()) << "a recentre should not end the scenario";
    if (sc.segments[i + 1].closed && !sc.segments[i + 1].recentre) before_closed = true;
  }
  EXPECT_EQ(recentres, 4);  // before fig.7's -30 deg, after fig.7, before fig.6, before the closed loop
  EXPECT_TRUE(before_closed);
}
