// Position solutions for a fixed actuator axis (ch.4 eqs 7-13) vs the forward map (eq 6), an independent
// closed form derived from eq 5, the seed's fig.2(b)/fig.6 positions, and the degenerate cases.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "rotamag/magnet/axis_map.h"
#include "rotamag/magnet/position_solutions.h"

namespace rotamag::magnet {
namespace {

Vec3 randomUnit(std::mt19937& g) {
  std::normal_distribution<double> n;
  return Vec3(n(g), n(g), n(g)).normalized();
}

TEST(PositionSolutions, EveryPositionGivesTheRequestedFieldAxis) {
  std::mt19937 g(21);
  for (int i = 0; i < 2000; ++i) {
    const Vec3 wh = randomUnit(g), wa = randomUnit(g);
    const double d = 0.15;
    const auto both = solvePositionsReversible(wh, wa, d);
    for (int s = 0; s < 2; ++s) {
      const PositionSolution& sol = both[s];
      ASSERT_EQ(sol.kind, PositionKind::kGeneral);
      ASSERT_EQ(sol.count, 2);
      EXPECT_LT((sol.actuator_axis - (s == 0 ? wa : Vec3(-wa))).norm(), 1e-15);
      for (int k = 0; k < 2; ++k) {
        const Vec3& p = sol.positions[k];
        EXPECT_NEAR(p.norm(), d, 1e-15);
        EXPECT_LT((fieldAxisFromActuatorAxis(sol.actuator_axis, p) - wh).norm(), 1e-9);
        EXPECT_LT((actuatorAxisFromFieldAxis(wh, p) - sol.actuator_axis).norm(), 1e-9);
      }
      EXPECT_GE(sol.positions[0].dot(wh), 0.0);  // +p̂ has gamma >= 0
      EXPECT_LT((sol.positions[0] + sol.positions[1]).norm(), 1e-15);
      // Independent closed form: from w_a ∝ 3 gamma p̂ - w_h with |H w_h| = sqrt(3 gamma^2 + 1),
      // +p̂ ∝ w_h + sqrt(3 gamma^2 + 1) w_a.
      const Vec3 alt = (wh + std::sqrt(3.0 * sol.gamma_sq + 1.0) * sol.actuator_axis).normalized();
      EXPECT_LT((sol.positions[0] / d - alt).norm(), 1e-9);
    }
    // The four positions are distinct.
    EXPECT_GT((both[0].positions[0] - both[1].positions[0]).norm(), 1e-6);
    EXPECT_GT((both[0].positions[0] - both[1].positions[1]).norm(), 1e-6);
  }
}

TEST(PositionSolutions, GammaRootsSatisfyEqs7And8) {
  for (double rho = -1.0; rho <= 1.0; rho += 0.01) {
    const double g2 = positionGammaSquared(rho);
    EXPECT_NEAR(9 * g2 * g2 - 3 * (2 + rho * rho) * g2 + (1 - rho * rho), 0.0, 1e-14);  // eq 8
    EXPECT_NEAR((3 * g2 - 1) / std::sqrt(3 * g2 + 1), rho, 1e-12);                      // eq 7 (sign too)
    if (rho >= 0) EXPECT_GE(g2, 1.0 / 3.0 - 1e-15); else EXPECT_LE(g2, 1.0 / 3.0 + 1e-15);  // eqs 9-11
  }
}

TEST(PositionSolutions, SeedFig2b) {
  // w_h = [0,-1,0], w_a = [0,0,-1] (p1 = +p̂, p2 = -p̂) and reversed [0,0,1] (p3, p4), |p| = 125 mm.
  const auto both = solvePositionsReversible(Vec3(0, -1, 0), Vec3(0, 0, -1), 0.125);
  const Vec3 p1 = both[0].positions[0], p2 = both[0].positions[1];
  const Vec3 p3 = both[1].positions[0], p4 = both[1].positions[1];
  // Seed fig.6(b) (= p1) and 6(c) (= p4): [0, -72.2, -102] and [0, 72.2, -102] mm (printed to 0.1 mm / 1 mm).
  EXPECT_LT((p1 - Vec3(0, -0.0722, -0.102)).norm(), 1e-4);
  EXPECT_LT((p4 - Vec3(0, 0.0722, -0.102)).norm(), 1e-4);
  // Exact values: 125 mm * [0, ∓1/sqrt(3), ∓sqrt(2/3)].
  EXPECT_LT((p1 - 0.125 * Vec3(0, -1 / std::sqrt(3.0), -std::sqrt(2.0 / 3.0))).norm(), 1e-15);
  EXPECT_LT((p2 + p1).norm(), 1e-16);
  EXPECT_LT((p3 - 0.125 * Vec3(0, -1 / std::sqrt(3.0), std::sqrt(2.0 / 3.0))).norm(), 1e-15);
  EXPECT_LT((p4 + p3).norm(), 1e-16);
  // p is the device relative to the magnet: p_z > 0 puts the magnet below the device — the seed's p2 and p3
  // "below the floor" solutions.
  EXPECT_GT(p2.z(), 0.0);
  EXPECT_GT(p3.z(), 0.0);
  EXPECT_LT(p1.z(), 0.0);
  EXPECT_LT(p4.z(), 0.0);
}

TEST(PositionSolutions, AxialAndRadialDegenerateCases) {
  const Vec3 wa = Vec3(0.3, -0.4, 0.8).normalized();
  const PositionSolution ax = solvePositions(wa, wa, 0.1);
  ASSERT_EQ(ax.kind, PositionKind::kAxial);
  ASSERT_EQ(ax.count, 2);
  for (int k = 0; k < 2; ++k) {
    EXPECT_LT(ax.positions[k].normalized().cross(wa).norm(), 1e-15);
    EXPECT_LT((fieldAxisFromActuatorAxis(wa, ax.positions[k]) - wa).norm(), 1e-12);
  }
  const PositionSolution rad = solvePositions(-wa, wa, 0.1);
  ASSERT_EQ(rad.kind, PositionKind::kRadial);
  EXPECT_EQ(rad.count, 0);
  EXPECT_LT((rad.plane_normal - wa).norm(), 1e-15);
  // Every position in the plane ⟂ plane_normal gives w_h = -w_a.
  const Vec3 u = wa.unitOrthogonal(), v = wa.cross(u);
  for (double a = 0; a < 2 * kPi; a += 0.5)
    EXPECT_LT((fieldAxisFromActuatorAxis(wa, std::cos(a) * u + std::sin(a) * v) + wa).norm(), 1e-12);
  // Reversing the spin swaps the two cases.
  const auto both = solvePositionsReversible(wa, wa, 0.1);
  EXPECT_EQ(both[0].kind, PositionKind::kAxial);
  EXPECT_EQ(both[1].kind, PositionKind::kRadial);
}

TEST(PositionSolutions, NearDegenerateStillRoundTrips) {
  const Vec3 wa = Vec3(0.3, -0.4, 0.8).normalized();
  const Vec3 t = wa.unitOrthogonal();
  for (double eps : {1e-3, 1e-5, 1e-7}) {
    for (double sgn : {1.0, -1.0}) {
      const Vec3 wh = (sgn * wa + eps * t).normalized();
      const PositionSolution sol = solvePositions(wh, wa, 1.0);
      ASSERT_EQ(sol.kind, PositionKind::kGeneral);
      for (int k = 0; k < 2; ++k)
        EXPECT_LT((fieldAxisFromActuatorAxis(wa, sol.positions[k]) - wh).norm(), 1e-8) << eps << " " << sgn;
    }
  }
}

}  // namespace
}  // namespace rotamag::magnet
