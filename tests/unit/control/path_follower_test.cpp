// Closed-loop path following against an independent simple plant: a velocity-commanded device whose
// achieved velocity is off by a gain (a viscosity error, seed ch.2 sec.4.4: 10-23 % for +-15 %) plus a
// sinking bias, measured at 30 fps with noise, through an acceleration cap like the planner's.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "rotamag/control/path_follower.h"

using namespace rotamag;

namespace {

struct SimResult {
  double max_cross_track_steady = 0;   // [m] away from corners
  double speed_error_steady = 0;       // relative, worst segment
  double hold_error = 0;               // [m] max |error| while holding the end
};

// Cross-track distance from p to the segment a-b.
double crossTrack(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 d = (b - a).normalized();
  const Vec3 r = p - a;
  return (r - r.dot(d) * d).norm();
}

SimResult runSquare(double gain, const Vec3& bias, unsigned seed) {
  PathFollowerConfig cfg;
  PathFollower f(cfg);
  const double side = 3e-3, speed = 0.2e-3;
  const std::vector<PathWaypoint> wps = {{Vec3(side, 0, 0), speed}, {Vec3(side, side, 0), speed},
                                         {Vec3(0, side, 0), speed}, {Vec3(0, 0, 0), speed}};
  Vec3 p = Vec3::Zero(), v_cmd = Vec3::Zero();
  f.setPath(wps, p);
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0, 8e-6);
  const double dt = 1.0 / 30, a_max = 1e-4;
  SimResult r;
  const double seg_time = side / speed;
  std::vector<double> seg_start_t, seg_end_t;
  std::vector<std::vector<std::pair<double, Vec3>>> seg_samples(4);
  for (int k = 0; k < int((4 * seg_time + 20) / dt); ++k) {
    const double t = k * dt;
    const Vec3 measured = p + Vec3(noise(rng), noise(rng), noise(rng));
    const auto& out = f.step(measured, dt);
    // the planner's acceleration cap
    const Vec3 dv = out.velocity - v_cmd;
    v_cmd += dv.norm() <= a_max * dt ? dv : Vec3(dv.normalized() * a_max * dt);
    p += (gain * v_cmd + bias) * dt;
    const int seg = int(t / seg_time);
    const double in_seg = t - seg * seg_time;
    if (seg < 4 && in_seg > 5.0 && in_seg < seg_time - 1.0) {  // steady part of each side
      const Vec3 a = seg == 0 ? Vec3::Zero() : wps[seg - 1].position;
      r.max_cross_track_steady = std::max(r.max_cross_track_steady, crossTrack(p, a, wps[seg].position));
      seg_samples[seg].push_back({t, p});
    }
    if (t > 4 * seg_time + 12) r.hold_error = std::max(r.hold_error, p.norm());
  }
  for (const auto& s : seg_samples) {
    const double dist = (s.back().second - s.front().second).norm();
    const double spd = dist / (s.back().first - s.front().first);
    r.speed_error_steady = std::max(r.speed_error_steady, std::abs(spd / speed - 1));
  }
  return r;
}

}  // namespace

TEST(PathFollower, SquareWithViscosityErrorsStaysOnTrack) {
  for (double gain : {0.8, 1.0, 1.23}) {
    const SimResult r = runSquare(gain, Vec3(0, 0, -(gain - 1) * 3e-4), 11);
    EXPECT_LT(r.max_cross_track_steady, 0.1e-3) << "gain " << gain;
    EXPECT_LT(r.speed_error_steady, 0.03) << "gain " << gain;
    EXPECT_LT(r.hold_error, 50e-6) << "gain " << gain;
  }
}

TEST(PathFollower, OpenLoopEquivalentWouldFail) {
  // Sanity check of the test itself: with no feedback the gain error shows up in full.
  PathFollowerConfig cfg;
  cfg.kp = 1e-9;
  cfg.ki = 0;
  PathFollower f(cfg);
  f.setPath({{Vec3(2e-3, 0, 0), 0.2e-3}}, Vec3::Zero());
  Vec3 p = Vec3::Zero();
  for (int k = 0; k < 150; ++k) {  // 5 s
    const auto& out = f.step(p, 1.0 / 30);
    p += 0.8 * out.velocity / 30;
  }
  // The reference ramps to 0.2 mm/s in 2 s at 1e-4 m/s^2: 0.2 mm + 3 s * 0.2 mm/s = 0.8 mm, times the gain.
  EXPECT_NEAR(p.x(), 0.8 * 0.8e-3, 2e-5);
}

TEST(PathFollower, AntiWindupBoundsTheIntegral) {
  PathFollowerConfig cfg;
  PathFollower f(cfg);
  f.setPath({{Vec3(0, 0, 0), 0}}, Vec3::Zero());
  // The device is stuck 1 mm away for a long time (e.g. against a wall).
  for (int k = 0; k < 3000; ++k) f.step(Vec3(1e-3, 0, 0), 0.1);
  const Vec3 v = f.step(Vec3(1e-3, 0, 0), 0.1).velocity;
  EXPECT_LE(v.norm(), cfg.max_speed + 1e-12);
  // Once released at the goal, the integral term is at most the clamp.
  Vec3 v0;
  for (int k = 0; k < 15; ++k) v0 = f.step(Vec3::Zero(), 0.1).velocity;  // let the low-pass settle
  EXPECT_LE(v0.norm(), cfg.max_integral_velocity + 1e-9);
}

TEST(PathFollower, BadInputRejectedWithoutChange) {
  PathFollower f;
  EXPECT_THROW(f.setPath({{Vec3(NAN, 0, 0), 0}}, Vec3::Zero()), std::invalid_argument);
  EXPECT_THROW(f.setPath({{Vec3(1e-3, 0, 0), 1.0}}, Vec3::Zero()), std::invalid_argument);
  EXPECT_THROW(f.setPath({}, Vec3::Zero()), std::invalid_argument);
  EXPECT_THROW(f.setPath({{Vec3(1e-3, 0, 0), 0}}, Vec3::Zero(), -1e-6), std::invalid_argument);
  EXPECT_THROW(f.setPath({{Vec3(1e-3, 0, 0), 0}}, Vec3::Zero(), NAN), std::invalid_argument);
  EXPECT_FALSE(f.active());
}

// PositionGoal.tolerance: "arrived" is judged against the goal's own tolerance (0 = the configured one),
// by the device's distance to the last waypoint once the reference has got there.
TEST(PathFollower, ArrivalUsesThePathTolerance) {
  PathFollowerConfig cfg;  // tolerance 30 um
  const Vec3 goal(0.5e-3, 0, 0);
  auto arrivedAt = [&](double tolerance, const Vec3& device) {
    PathFollower f(cfg);
    f.setPath({{goal, 0}}, Vec3::Zero(), tolerance);
    bool arrived = false;
    for (int k = 0; k < 3000 && !f.output().reference_at_end; ++k) arrived = f.step(device, 0.05).arrived;
    EXPECT_TRUE(f.output().reference_at_end);
    return f.step(device, 0.05).arrived || arrived;
  };
  const Vec3 off40(0.5e-3 + 40e-6, 0, 0), off20(0.5e-3, 20e-6, 0);
  EXPECT_TRUE(arrivedAt(0, off20));      // configured 30 um
  EXPECT_FALSE(arrivedAt(0, off40));
  EXPECT_TRUE(arrivedAt(50e-6, off40));  // goal's own 50 um
  EXPECT_FALSE(arrivedAt(10e-6, off20)); // goal's own 10 um
}
