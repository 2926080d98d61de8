// The permanent-magnet rig end to end (seed ch.4): plant simulator with the actuator magnet and the rolling sphere,
// the actuator-motor drive and the field planner as real processes on the simulated clock. The planner re-solves
// the magnet's spin axis from eq 5 at every step, from the device's position and the magnet's measured one; the
// test checks what the plant does: the field axis the magnet makes at the device (eq 6 of the magnet's actual
// spin axis, from rotamag/magnet/state) and how the sphere rolls.
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "rotamag/dds/msg_convert.h"
#include "support/magnet_stack.h"

using namespace rotamag;
using namespace rotamag::testing;

namespace {

constexpr double kRadius = 6.35e-3;  // deploy/config/devices/rolling_sphere.yaml

struct Stats {
  double max_axis_error_deg = 0, mean_axis_error_deg = 0;
  Vec3 mean_velocity = Vec3::Zero();
};

Stats stats(const std::vector<MagnetRigSample>& r, const Vec3& w_h) {
  Stats s;
  if (r.size() < 2) return s;
  for (const auto& x : r) {
    const double e = fieldAxisErrorDeg(x, w_h);
    s.max_axis_error_deg = std::max(s.max_axis_error_deg, e);
    s.mean_axis_error_deg += e / r.size();
  }
  s.mean_velocity = (r.back().device - r.front().device) / (r.back().t - r.front().t);
  return s;
}

msg::MagnetTask rollTask(const Vec3& direction, double spin_rate) {
  msg::MagnetTask t;
  t.placement(msg::PLACEMENT_RELATIVE);
  t.direction(rotamag::dds::toMsg(direction));
  t.offset(rotamag::dds::toMsg(Vec3(0, 0, -0.15)));  // p: the device 15 cm below the magnet (the radial position)
  t.spin_rate(spin_rate);
  t.profile(msg::SPIN_PROFILE_CONSTANT);
  t.enable(true);
  return t;
}

}  // namespace

// Fig.6(a)/7(a) with the sphere: the magnet held 15 cm above, the field turning about z x v. A sphere rolling
// without slip while synchronous moves at r times the field's mean rate, which in the radial position is the
// magnet's (1.2 rad/s here, below eq 20's 1.96 rad/s there).
TEST(MagnetRig, RelativePlacementRollsTheSphereWithTheFieldAxisHeld) {
  MagnetStack stack({"magnet_rig_relative"});
  stack.waitReady();
  const double rate = 1.2;
  stack.sendTask(rollTask(Vec3::UnitX(), rate));
  stack.advance(6.0);  // the magnet comes down from the retract point (<= 50 mm/s) and turns its axis
  auto st = stack.latestPlanner();
  ASSERT_TRUE(st && st->active()) << stack.logs();
  const auto rec = stack.record(8.0);
  ASSERT_GT(rec.size(), 500u) << stack.logs();
  const Stats s = stats(rec, Vec3::UnitY());
  std::printf("relative: v = [%.3f %.3f %.3f] mm/s (r w = %.3f), field axis error mean %.3f max %.3f deg\n",
              s.mean_velocity.x() * 1e3, s.mean_velocity.y() * 1e3, s.mean_velocity.z() * 1e3, kRadius * rate * 1e3,
              s.mean_axis_error_deg, s.max_axis_error_deg);
  EXPECT_NEAR(s.mean_velocity.x(), kRadius * rate, 0.1 * kRadius * rate);
  EXPECT_LT(std::abs(s.mean_velocity.y()), 0.05 * kRadius * rate);
  EXPECT_LT(s.max_axis_error_deg, 0.5);
  // The magnet followed the device (relative placement): 15 cm above it.
  EXPECT_LT((rec.back().magnet - (rec.back().device + Vec3(0, 0, 0.15))).norm(), 2e-3);
}

// Fig.7(b): the magnet follows a rectangular detour independent of the sphere (along x, up 40 mm, along x, back
// down); eq 5 keeps the field at the device turning about w_h = y; the sphere keeps rolling at its straight-run
// speed (within 30 %).
TEST(MagnetRig, TrajectoryDetourKeepsTheFieldAxisAndTheSpeed) {
  MagnetStack stack({"magnet_rig_detour"});
  stack.waitReady();
  const auto start = stack.latest();
  ASSERT_TRUE(start);
  const double rate = 0.6, slow = 3.16e-3, fast = 9.47e-3;
  const Vec3 a = start->device + Vec3(-0.01, 0, 0.15);
  std::vector<Vec3> corners{a, a + Vec3(0.04, 0, 0), a + Vec3(0.04, 0, 0.04), a + Vec3(0.08, 0, 0.04),
                            a + Vec3(0.08, 0, 0), a + Vec3(0.14, 0, 0)};
  std::vector<double> speeds{0, slow, fast, slow, fast, slow};
  msg::MagnetTask t;
  t.placement(msg::PLACEMENT_TRAJECTORY);
  t.field_axis(rotamag::dds::toMsg(Vec3::UnitY()));  // the seed's fixed w_h (fig.7: [-1, 0, 0] in its frame)
  t.direction(rotamag::dds::toMsg(Vec3::UnitX()));
  for (std::size_t i = 0; i < corners.size(); ++i) {
    msg::MagnetWaypoint w;
    w.position(rotamag::dds::toMsg(corners[i]));
    w.speed(speeds[i]);
    t.trajectory().push_back(w);
  }
  t.spin_rate(rate);
  t.profile(msg::SPIN_PROFILE_CONSTANT);
  t.enable(true);
  stack.sendTask(t);
  stack.advance(4.0);  // down from the retract point to the trajectory
  const auto straight = stack.record(6.0);             // first leg (the trajectory's t = 4..10 s)
  stack.advance(2.7);                                  // leg ends at t = 12.7 s
  const auto detour = stack.record(4.2 + 12.7 + 4.2);  // up, across, down (t = 12.7 .. 33.8 s)
  const Stats s0 = stats(straight, Vec3::UnitY()), s1 = stats(detour, Vec3::UnitY());
  const double z_span = [&] {
    double lo = 1e9, hi = -1e9;
    for (const auto& x : detour) lo = std::min(lo, x.magnet.z()), hi = std::max(hi, x.magnet.z());
    return hi - lo;
  }();
  std::printf("detour: straight %.3f mm/s, detour %.3f mm/s (r w = %.3f); field axis error max %.3f / %.3f deg; "
              "magnet rose %.1f mm\n",
              s0.mean_velocity.x() * 1e3, s1.mean_velocity.x() * 1e3, kRadius * rate * 1e3, s0.max_axis_error_deg,
              s1.max_axis_error_deg, z_span * 1e3);
  EXPECT_GT(z_span, 0.035) << "the magnet did not follow the detour\n" << stack.logs();
  EXPECT_GT(s0.mean_velocity.x(), 0.5 * kRadius * rate);
  EXPECT_NEAR(s1.mean_velocity.x(), s0.mean_velocity.x(), 0.3 * s0.mean_velocity.x());
  EXPECT_LT(s0.max_axis_error_deg, 0.5);
  EXPECT_LT(s1.max_axis_error_deg, 0.5);
}

// Killing the planner: the motor drive's watchdog (0.5 s, motor_drive.yaml) starts its safe action — retract
// while spinning, stop the spin only once far — and the magnet ends at the retract point, still.
TEST(MagnetRig, PlannerKilledDriveRetracts) {
  MagnetStack stack({"magnet_rig_planner_killed"});
  stack.waitReady();
  stack.sendTask(rollTask(Vec3::UnitX(), 1.0));
  stack.advance(5.0);
  auto d = stack.latestDrive();
  ASSERT_TRUE(d && !d->retracting() && d->spin_rate() > 0.5) << stack.logs();
  stack.planner()->kill9();
  const double killed = stack.now();
  double retracting_after = -1;
  for (int i = 0; i < 300 && retracting_after < 0; ++i) {
    stack.advance(0.01);
    d = stack.latestDrive();
    if (d && d->retracting()) retracting_after = stack.now() - killed;
  }
  std::printf("planner killed: retracting after %.3f s of model time\n", retracting_after);
  ASSERT_GT(retracting_after, 0) << stack.logs();
  EXPECT_LT(retracting_after, 0.5 + 0.2);  // the watchdog plus the status period and a setpoint's age
  bool at_retract = false;
  for (int i = 0; i < 200 && !at_retract; ++i) {
    stack.advance(0.1);
    d = stack.latestDrive();
    at_retract = d && d->at_retract();
  }
  EXPECT_TRUE(at_retract) << stack.logs();
  const auto last = stack.latest();
  ASSERT_TRUE(last);
  EXPECT_EQ(last->spin_rate, 0.0);
  EXPECT_GT(last->magnet.z() - last->device.z(), 0.25);
}
