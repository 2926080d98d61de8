// Scenario format and the commanded velocity profile (ramps, staircase ramps, constant-speed turns).
#include <cmath>

#include <gtest/gtest.h>

#include "rotamag/bench/scenario.h"
#include "scenario_test_util.h"

using namespace rotamag;
using namespace rotamag::bench;

namespace {
constexpr double kDeg = kPi / 180.0;

const char* kBasic = R"(
name: basic
segments:
  - name: hover
    duration: 10
    velocity: [0, 0, 0]
  - name: up
    duration: 10
    velocity: {speed: 2.0e-4, elevation_deg: 30, azimuth_deg: 90}
    ramp: 4
  - name: steps
    duration: 4
    velocity: [4.0e-4, 0, 0]
    ramp: 4
    ramp_steps: 4
  - name: turn
    duration: 12
    velocity: {speed: 1.0e-4}
    ramp: 2
    turn: {to_azimuth_deg: 180}
  - name: keep
    duration: 5
)";

using rotamag::bench::testing::errorOf;
}  // namespace

TEST(Scenario, ParsesSegmentsAndTimes) {
  const Scenario sc = parseScenario(kBasic, "s.yaml");
  ASSERT_EQ(sc.segments.size(), 5u);
  EXPECT_EQ(sc.device_id, "swimmer1");
  EXPECT_DOUBLE_EQ(sc.rate_hz, 20);
  EXPECT_DOUBLE_EQ(sc.segments[1].start, 10);
  EXPECT_DOUBLE_EQ(sc.duration(), 41);
  // {speed, elevation, azimuth}: 30 deg up, along +y.
  const Vec3 v = sc.segments[1].velocity;
  EXPECT_NEAR(v.norm(), 2e-4, 1e-15);
  EXPECT_NEAR(v.x(), 0, 1e-15);
  EXPECT_NEAR(v.y(), 2e-4 * std::cos(30 * kDeg), 1e-15);
  EXPECT_NEAR(v.z(), 1e-4, 1e-15);
  // A segment without velocity keeps the previous one's final command: the end of the U-turn, along -x.
  EXPECT_NEAR(sc.segments[4].velocity.x(), -1e-4, 1e-12);
  EXPECT_NEAR(sc.segments[4].velocity.y(), 0, 1e-12);
}

TEST(Scenario, LinearAndStaircaseRamps) {
  const Scenario sc = parseScenario(kBasic, "s.yaml");
  const Vec3 target = sc.segments[1].velocity;
  EXPECT_NEAR((sc.velocityAt(5) - Vec3::Zero()).norm(), 0, 1e-18);
  EXPECT_NEAR((sc.velocityAt(11) - 0.25 * target).norm(), 0, 1e-15);  // 1 s into a 4 s ramp
  EXPECT_NEAR((sc.velocityAt(13) - 0.75 * target).norm(), 0, 1e-15);
  EXPECT_NEAR((sc.velocityAt(15) - target).norm(), 0, 1e-15);
  // Staircase from target to (4e-4,0,0) in 4 steps at 21, 22, 23 s and the last at the segment's end.
  const Vec3 to(4e-4, 0, 0);
  EXPECT_NEAR((sc.velocityAt(20.5) - target).norm(), 0, 1e-15);
  EXPECT_NEAR((sc.velocityAt(21.5) - (target + 0.25 * (to - target))).norm(), 0, 1e-15);
  EXPECT_NEAR((sc.velocityAt(23.9) - (target + 0.75 * (to - target))).norm(), 0, 1e-15);
}

TEST(Scenario, TurnKeepsTheSpeedAndSweepsTheAzimuth) {
  const Scenario sc = parseScenario(kBasic, "s.yaml");
  const Segment& turn = sc.segments[3];
  ASSERT_TRUE(turn.turn.has_value());
  EXPECT_DOUBLE_EQ(turn.turn->duration, 10);  // default: what the ramp leaves of the segment
  const double t_turn = turn.start + turn.ramp;
  for (double f : {0.0, 0.1, 0.37, 0.5, 0.8, 1.0}) {
    const Vec3 v = sc.velocityAt(t_turn + f * turn.turn->duration);
    EXPECT_NEAR(v.norm(), 1e-4, 1e-15) << f;
    EXPECT_NEAR(std::atan2(v.y(), v.x()), f * kPi, 1e-9) << f;  // counter-clockwise 0 -> 180 deg
    EXPECT_NEAR(v.z(), 0, 1e-18);
  }
  EXPECT_NEAR((sc.finalVelocity(3) - Vec3(-1e-4, 0, 0)).norm(), 0, 1e-15);
  // After the end of the scenario: the last command holds.
  EXPECT_NEAR((sc.velocityAt(1000) - Vec3(-1e-4, 0, 0)).norm(), 0, 1e-15);
}

TEST(Scenario, DurationScaleShortensEverything) {
  const Scenario sc = parseScenario(kBasic, "s.yaml", 0.1);
  EXPECT_NEAR(sc.duration(), 4.1, 1e-12);
  EXPECT_NEAR(sc.segments[1].ramp, 0.4, 1e-12);
  EXPECT_NEAR(sc.segments[3].turn->duration, 1.0, 1e-12);
  EXPECT_NEAR((sc.velocityAt(1.1) - 0.25 * sc.segments[1].velocity).norm(), 0, 1e-15);
  EXPECT_THROW(parseScenario(kBasic, "s.yaml", 0), ScenarioError);
}

TEST(Scenario, ErrorsNameTheKey) {
  EXPECT_NE(errorOf("segments:\n  - {duration: 1, velocty: [0,0,0]}\n").find("unknown key 'velocty'"), std::string::npos);
  EXPECT_NE(errorOf("segments:\n  - {velocity: [0,0,0]}\n").find("missing 'duration'"), std::string::npos);
  EXPECT_NE(errorOf("segments:\n  - {duration: 1, velocity: [0,0]}\n").find("3 components"), std::string::npos);
  EXPECT_NE(errorOf("segments:\n  - {duration: 1, ramp: 2}\n").find("longer than the segment"), std::string::npos);
  EXPECT_NE(errorOf("segments:\n  - {duration: 1, velocity: [0,0,0], turn: {to_azimuth_deg: 90}}\n").find("non-zero velocity"),
            std::string::npos);
  EXPECT_NE(errorOf("segments:\n  - {duration: 1, velocity: {speed: 1e-4, elevation_deg: 100}}\n").find("[-90, 90]"),
            std::string::npos);
  EXPECT_NE(errorOf("segments: []\n").find("non-empty"), std::string::npos);
  const std::string e = errorOf("segments:\n  - duration: 1\n  - duration: -2\n");
  EXPECT_NE(e.find("s.yaml:3"), std::string::npos) << e;
  EXPECT_NE(e.find("segments[1].duration"), std::string::npos) << e;
}

// deploy/bench.sh's default (issue 12, first contact within 10 min): the same seed figures as ch2.yaml at the same
// speeds and directions, in open and in closed loop, with ch2.yaml's closed-loop bounds, in less than half its time.
TEST(Scenario, ShippedFirstLookFliesEveryCh2FigureInHalfTheTime) {
  const std::string dir = std::string(ROTAMAG_BENCH_SOURCE_DIR) + "/deploy/scenarios/";
  const Scenario full = loadScenario(dir + "ch2.yaml");
  const Scenario look = loadScenario(dir + "ch2_first_look.yaml");
  EXPECT_LT(look.duration(), 0.5 * full.duration());
  EXPECT_LE(look.duration(), 240.0);
  // Every reported figure of ch2.yaml is in the first look, open and closed, commanded alike, with the same bounds.
  auto find = [](const Scenario& sc, const std::string& group, bool closed) -> const Segment* {
    const Segment* last = nullptr;  // fig.8's open-loop row with a bound is its last straight leg
    for (const auto& s : sc.segments) {
      if (s.report && s.group() == group && s.closed == closed && !s.recentre) last = &s;
    }
    return last;
  };
  int figures = 0;
  for (const auto& f : full.segments) {
    if (!f.report || f.recentre || f.figure.empty() || f.figure == "square 3 mm") continue;
    const Segment* l = find(look, f.group(), f.closed);
    ASSERT_NE(l, nullptr) << f.group() << (f.closed ? " closed" : " open");
    const Segment* lf = find(full, f.group(), f.closed);
    if (lf != &f) continue;  // compare the group's last row of each mode
    ++figures;
    if (f.closed) {
      EXPECT_EQ(l->hold, f.hold) << f.name;
      EXPECT_NEAR(l->pathSpeed(), f.pathSpeed(), 1e-12) << f.name;
      if (f.straightPath()) {
        EXPECT_LT((l->pathDirection() - f.pathDirection()).norm(), 1e-4) << f.name;
      }
      EXPECT_EQ(l->expect.cross_track_um, f.expect.cross_track_um) << f.name;
      EXPECT_EQ(l->expect.hold_error_um, f.expect.hold_error_um) << f.name;
      EXPECT_EQ(l->expect.speed_error, f.expect.speed_error) << f.name;
      // The closed-loop speed is measured over 15-85 % of the path's expected time: no shorter than ch2.yaml's at
      // 0.35 mm/s, whose window already starts near the end of the reference's 3.5 s acceleration at the cap.
      if (f.pathSpeed() >= 0.35e-3) {
        EXPECT_GE(l->expected_duration, f.expected_duration - 1e-9) << f.name;
      }
    } else {
      EXPECT_LT((l->velocity - f.velocity).norm(), 1e-12) << f.name;
      EXPECT_EQ(l->expect.speed_error, f.expect.speed_error) << f.name;
      EXPECT_EQ(l->expect.direction_error_deg, f.expect.direction_error_deg) << f.name;
      // At least 3.6 s of steady flight in the window (the last 60 %, after the ramp).
      EXPECT_GE(std::min(0.6 * l->duration, l->end() - l->steadyFrom()), 3.6) << f.name;
    }
  }
  EXPECT_EQ(figures, 10);  // hover, fig.7 +30, fig.7 -30, fig.8, fig.6: open and closed (hover's is the hold)
  for (size_t i = 1; i < look.segments.size(); ++i) {
    const auto& s = look.segments[i];
    if (s.ramp > 0) {
      EXPECT_LE((s.velocity - look.finalVelocity(static_cast<int>(i) - 1)).norm() / s.ramp, 1e-4) << s.name;
    }
    if (s.turn) {
      EXPECT_NEAR(s.turn->duration, 15.0, 1e-9) << s.name;  // the U-turn at the seed's 0.2 mm/s, as ch2.yaml
    }
  }
  EXPECT_EQ(look.segments.front().velocity.norm(), 0.0);
}

TEST(Scenario, ShippedCh2MatchesTheSeedExperiments) {
  const Scenario sc = loadScenario(std::string(ROTAMAG_BENCH_SOURCE_DIR) + "/deploy/scenarios/ch2.yaml");
  bool fig6 = false, up30 = false, down30 = false, uturn = false;
  for (const auto& s : sc.segments) {
    const double speed = s.velocity.norm();
    const double el = std::atan2(s.velocity.z(), std::hypot(s.velocity.x(), s.velocity.y())) / kDeg;
    if (!s.turn && std::abs(speed - 0.35e-3) < 1e-12 && std::abs(el) < 1e-9 && s.ramp == 0 && s.duration >= 15) fig6 = true;
    if (!s.turn && std::abs(speed - 0.1e-3) < 1e-12 && std::abs(el - 30) < 1e-9) up30 = true;
    if (!s.turn && std::abs(speed - 0.1e-3) < 1e-12 && std::abs(el + 30) < 1e-9) down30 = true;
    if (s.turn && std::abs(std::abs(s.turn->to_azimuth - std::atan2(s.velocity.y(), s.velocity.x())) - kPi) < 1e-9) uturn = true;
  }
  EXPECT_TRUE(fig6);
  EXPECT_TRUE(up30);
  EXPECT_TRUE(down30);
  EXPECT_TRUE(uturn);
  EXPECT_EQ(sc.segments.front().velocity.norm(), 0.0);  // starts hovering
  EXPECT_EQ(sc.segments.back().velocity.norm(), 0.0);   // and ends hovering
  // Every ramp respects the planner's acceleration cap (planner.yaml: 1e-4 m/s^2) in its steps' mean rate.
  for (size_t i = 1; i < sc.segments.size(); ++i) {
    const auto& s = sc.segments[i];
    if (s.ramp > 0) {
      EXPECT_LE((s.velocity - sc.finalVelocity(static_cast<int>(i) - 1)).norm() / s.ramp, 1e-4) << s.name;
    }
  }
}
