// Where the magnet goes (seed ch.4 sec. II-A, IV): eq 5 for a given magnet position against the forward map of
// eq 6, the fixed-axis choice among the eq 13 solutions against the seed's fig.6(b)/(c) and fig.2(a) geometry
// (the floor rules out two of four, the force picks between the others), lines of sight, and the mean force
// against finite differences of the field magnitude.
#include <gtest/gtest.h>

#include <random>

#include "rotamag/magnet/axis_map.h"
#include "rotamag/magnet/dipole_field.h"
#include "rotamag/planner/magnet_placement.h"
#include "rotamag/planner/magnet_trajectory.h"

using namespace rotamag;

namespace {

Vec3 randomUnit(std::mt19937& g) {
  std::normal_distribution<double> n(0, 1);
  return Vec3(n(g), n(g), n(g)).normalized();
}

TEST(MagnetPlacement, FreeAxisReproducesTheFieldAxisAtRandomPoses) {
  std::mt19937 g(7);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  for (int k = 0; k < 200; ++k) {
    const Vec3 magnet(u(g), u(g), u(g) + 0.3), device(u(g), u(g), u(g));
    const Vec3 w_h = randomUnit(g);
    const MagnetAim a = aimFreeAxis(magnet, device, w_h);
    ASSERT_TRUE(a.ok);
    EXPECT_NEAR(a.actuator_axis.norm(), 1.0, 1e-12);
    const Vec3 back = magnet::fieldAxisFromActuatorAxis(a.actuator_axis, device - magnet);  // eq 6
    EXPECT_LT((back - w_h).norm(), 1e-9) << k;
  }
  EXPECT_FALSE(aimFreeAxis(Vec3::Zero(), Vec3::Zero(), Vec3::UnitX()).ok);
  EXPECT_FALSE(aimFreeAxis(Vec3::UnitZ(), Vec3::Zero(), Vec3::Zero()).ok);
}

// Seed ch.4 sec. IV-B: w_h = [0, -1, 0], the spin axis constrained to z (either sense), |p| = 125 mm. Of the four
// eq 13 solutions two put the magnet below the floor; the others are fig.6(b) p = [0, -72.2, -102] mm and
// fig.6(c) p = [0, 72.2, -102] mm (p: device relative to the magnet, the device below the magnet here).
TEST(MagnetPlacement, FixedAxisSkipsTheFloorAndPicksTheHelpfulForce) {
  PlacementLimits lim;
  lim.box_min = Vec3(-0.3, -0.3, 0.02);  // the floor: the magnet centre stays 2 cm above the device's plane
  lim.box_max = Vec3(0.3, 0.3, 0.4);
  const Vec3 device = Vec3::Zero();
  const Vec3 w_h(0, -1, 0);
  const double m_a = 12.7, m_d = 0.296;
  // The magnet at the device's -y side (fig.6(c)) pulls it toward -y.
  const MagnetAim minus_y = aimFixedAxis(device, w_h, Vec3::UnitZ(), 0.125, lim, m_a, m_d, Vec3(0, -1, 0));
  ASSERT_TRUE(minus_y.ok) << minus_y.reason;
  EXPECT_EQ(minus_y.candidates, 4);
  EXPECT_EQ(minus_y.feasible, 2);
  const Vec3 p_c = device - minus_y.magnet_position;
  EXPECT_NEAR(p_c.x(), 0.0, 1e-6);
  EXPECT_NEAR(p_c.y(), 0.0722, 2e-4);
  EXPECT_NEAR(p_c.z(), -0.102, 2e-4);
  EXPECT_GT(minus_y.force_score, 0);
  // The field at the device turns about w_h for the chosen sense (eq 6).
  EXPECT_LT((magnet::fieldAxisFromActuatorAxis(minus_y.actuator_axis, p_c) - w_h).norm(), 1e-9);
  EXPECT_NEAR(std::abs(minus_y.actuator_axis.z()), 1.0, 1e-12);

  const MagnetAim plus_y = aimFixedAxis(device, w_h, Vec3::UnitZ(), 0.125, lim, m_a, m_d, Vec3(0, 1, 0));
  ASSERT_TRUE(plus_y.ok);
  const Vec3 p_b = device - plus_y.magnet_position;
  EXPECT_NEAR(p_b.y(), -0.0722, 2e-4);
  EXPECT_NEAR(p_b.z(), -0.102, 2e-4);
  // The two feasible solutions need opposite spin senses (fig.2(a): p1 with w_a = -z, p4 with +z).
  EXPECT_LT(plus_y.actuator_axis.dot(minus_y.actuator_axis), -0.999);
  EXPECT_NEAR(plus_y.actuator_axis.z(), -1.0, 1e-12);  // p = [0, -72.2, -102]: w_a = [0, 0, -1] from eq 5
}

TEST(MagnetPlacement, FixedAxisKeepsOffTheCamerasLinesOfSight) {
  PlacementLimits lim;
  lim.box_min = Vec3(-0.3, -0.3, 0.02);
  lim.box_max = Vec3(0.3, 0.3, 0.4);
  const Vec3 w_h(0, -1, 0);
  const MagnetAim free = aimFixedAxis(Vec3::Zero(), w_h, Vec3::UnitZ(), 0.125, lim, 12.7, 0.3, Vec3(0, -1, 0));
  ASSERT_TRUE(free.ok);
  // A camera beyond the preferred position, on the line device -> magnet: that position now occludes it.
  lim.cameras.push_back(2.0 * free.magnet_position);
  const MagnetAim other = aimFixedAxis(Vec3::Zero(), w_h, Vec3::UnitZ(), 0.125, lim, 12.7, 0.3, Vec3(0, -1, 0));
  ASSERT_TRUE(other.ok);
  EXPECT_EQ(other.feasible, 1);
  EXPECT_GT((other.magnet_position - free.magnet_position).norm(), 0.1);
  EXPECT_LT(other.force_score, 0);  // the remaining one trails the device (fig.6(b)): its force hinders
  lim.cameras.push_back(2.0 * other.magnet_position);
  const MagnetAim none = aimFixedAxis(Vec3::Zero(), w_h, Vec3::UnitZ(), 0.125, lim, 12.7, 0.3, Vec3(0, -1, 0));
  EXPECT_FALSE(none.ok);
  EXPECT_NE(none.reason.find("2 on a line of sight"), std::string::npos) << none.reason;
}

TEST(MagnetPlacement, RadialCaseSamplesThePlane) {
  PlacementLimits lim;
  lim.box_min = Vec3(-0.3, -0.3, 0.05);
  lim.box_max = Vec3(0.3, 0.3, 0.4);
  // w_h = -w_a: the radial case, every p ⟂ w_a works; only those with the magnet above z = 0.05 are feasible.
  const MagnetAim a = aimFixedAxis(Vec3::Zero(), Vec3::UnitX(), -Vec3::UnitX(), 0.15, lim, 12.7, 0.3, Vec3::Zero());
  ASSERT_TRUE(a.ok) << a.reason;
  EXPECT_GT(a.candidates, 70);
  EXPECT_GT(a.magnet_position.z(), 0.05);
  EXPECT_NEAR(a.magnet_position.x(), 0.0, 1e-12);
  EXPECT_NEAR(a.magnet_position.norm(), 0.15, 1e-12);
  const Vec3 p = -a.magnet_position;
  EXPECT_LT((magnet::fieldAxisFromActuatorAxis(a.actuator_axis, p) - Vec3::UnitX()).norm(), 1e-9);
}

// A device moment along the local field: U = -m_d |B|, so the force is m_d grad|B|; averaged over a revolution,
// by central differences of |B| (independent of eq 21).
TEST(MagnetPlacement, MeanForceMatchesFiniteDifferencesOfTheFieldMagnitude) {
  const Vec3 p(0.03, 0.072, -0.1);
  const Vec3 w_a = Vec3(0.2, -0.1, 1.0).normalized();
  const double m_a = 12.7, m_d = 0.3;
  const int n = 36;
  const Vec3 u = w_a.unitOrthogonal(), v = w_a.cross(u);
  Vec3 fd = Vec3::Zero();
  const double h = 1e-6;
  for (int k = 0; k < n; ++k) {
    const double th = 2 * kPi * k / n;
    const Vec3 ma = m_a * (std::cos(th) * u + std::sin(th) * v);
    for (int i = 0; i < 3; ++i) {
      Vec3 e = Vec3::Zero();
      e[i] = h;
      fd[i] += m_d * (magnet::dipoleFieldB(ma, p + e).norm() - magnet::dipoleFieldB(ma, p - e).norm()) / (2 * h);
    }
  }
  fd /= n;
  const Vec3 f = meanForceOverRevolution(p, w_a, m_a, m_d, n);
  EXPECT_LT((f - fd).norm(), 1e-6 * fd.norm()) << f.transpose() << " vs " << fd.transpose();
  EXPECT_LT(f.dot(p), 0);  // attractive: toward the magnet
}

TEST(MagnetPlacement, SightlineGeometry) {
  EXPECT_TRUE(occludesSightline(Vec3(0, 0, 0.5), Vec3::Zero(), Vec3(0, 0, 1), 0.02));
  EXPECT_TRUE(occludesSightline(Vec3(0.015, 0, 0.5), Vec3::Zero(), Vec3(0, 0, 1), 0.02));
  EXPECT_FALSE(occludesSightline(Vec3(0.03, 0, 0.5), Vec3::Zero(), Vec3(0, 0, 1), 0.02));
  EXPECT_FALSE(occludesSightline(Vec3(0, 0, 1.5), Vec3::Zero(), Vec3(0, 0, 1), 0.02));  // behind the camera
}

// Seed ch.4 fig.7(b): parallel to the lumen (3.16 mm/s) until t = 33 s, a vertical jog at 9.47 mm/s until 44 s,
// parallel at 3.16 mm/s until 77 s, back down at 9.47 mm/s, then parallel again.
TEST(MagnetTrajectory, SeedRectangularDetour) {
  const double slow = 3.16e-3, fast = 9.47e-3;
  const Vec3 a(0, 0, 0.15);
  const Vec3 b = a + Vec3(slow * 33, 0, 0);
  const Vec3 c = b + Vec3(0, 0, fast * 11);
  const Vec3 d = c + Vec3(slow * 33, 0, 0);
  const Vec3 e = d - Vec3(0, 0, fast * 11);
  const Vec3 f = e + Vec3(slow * 20, 0, 0);
  const MagnetTrajectory t({{a, 0}, {b, slow}, {c, fast}, {d, slow}, {e, fast}, {f, slow}});
  EXPECT_NEAR(t.duration(), 33 + 11 + 33 + 11 + 20, 1e-9);
  EXPECT_LT((t.at(33) - b).norm(), 1e-12);
  EXPECT_LT((t.at(44) - c).norm(), 1e-12);
  EXPECT_LT((t.at(77) - d).norm(), 1e-12);
  EXPECT_LT((t.at(38.5) - (b + Vec3(0, 0, fast * 5.5))).norm(), 1e-12);
  EXPECT_LT((t.at(-1) - a).norm(), 1e-12);
  EXPECT_LT((t.at(1e3) - f).norm(), 1e-12);
  EXPECT_THROW(MagnetTrajectory(std::vector<TrajectoryWaypoint>{}), std::invalid_argument);
  EXPECT_THROW(MagnetTrajectory({{a, 0}, {b, 0}}), std::invalid_argument);
  EXPECT_THROW(MagnetTrajectory({{a, 0}, {Vec3(NAN, 0, 0), 1}}), std::invalid_argument);
}

}  // namespace

namespace {

// Where two branches score alike, the one the magnet is on is kept (no shuttling between them); with no previous
// position the force decides; a previous position far from every candidate does not bind.
TEST(MagnetPlacement, FixedAxisKeepsItsBranch) {
  PlacementLimits lim;
  lim.box_min = Vec3(-0.3, -0.3, 0.02);
  lim.box_max = Vec3(0.3, 0.3, 0.4);
  const Vec3 w_h(0, -1, 0);
  const MagnetAim helpful = aimFixedAxis(Vec3::Zero(), w_h, Vec3::UnitZ(), 0.125, lim, 12.7, 0.3, Vec3(0, -1, 0));
  const MagnetAim other = aimFixedAxis(Vec3::Zero(), w_h, Vec3::UnitZ(), 0.125, lim, 12.7, 0.3, Vec3(0, 1, 0));
  ASSERT_TRUE(helpful.ok && other.ok);
  ASSERT_GT((helpful.magnet_position - other.magnet_position).norm(), 0.1);
  // On the other branch (1 mm from it after the device moved): it stays there although the force prefers the first.
  const Vec3 prev = other.magnet_position + Vec3(0.001, 0, 0);
  const MagnetAim kept =
      aimFixedAxis(Vec3::Zero(), w_h, Vec3::UnitZ(), 0.125, lim, 12.7, 0.3, Vec3(0, -1, 0), &prev);
  EXPECT_LT((kept.magnet_position - other.magnet_position).norm(), 1e-12);
  EXPECT_LT(kept.force_score, helpful.force_score);
  const Vec3 far(0.25, 0.25, 0.3);
  const MagnetAim free =
      aimFixedAxis(Vec3::Zero(), w_h, Vec3::UnitZ(), 0.125, lim, 12.7, 0.3, Vec3(0, -1, 0), &far);
  EXPECT_LT((free.magnet_position - helpful.magnet_position).norm(), 1e-12);
}

}  // namespace
