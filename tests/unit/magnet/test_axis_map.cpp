// Axis maps (ch.4 eqs 5, 6, 23, 24) vs round trips, a brute-force sampling of B over one magnet revolution,
// the degenerate positions and the seed's fig.5/fig.6 poses.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "rotamag/magnet/axis_map.h"
#include "rotamag/magnet/dipole_field.h"

namespace rotamag::magnet {
namespace {

Vec3 randomUnit(std::mt19937& g) {
  std::normal_distribution<double> n;
  return Vec3(n(g), n(g), n(g)).normalized();
}

// Brute force: spin m_a right-handed about w_a, sample B at p, fit the plane (least-variance direction of the
// samples' second moment about the origin — they lie in a plane through 0), orient by successive samples.
Vec3 sampledFieldAxis(const Vec3& w_a, const Vec3& p, int n = 360) {
  const Vec3 a = w_a.normalized(), u = a.unitOrthogonal(), v = a.cross(u);
  Mat3 s = Mat3::Zero();
  Vec3 sense = Vec3::Zero(), prev = Vec3::Zero();
  for (int k = 0; k <= n; ++k) {
    const double th = 2.0 * kPi * k / n;
    const Vec3 b = dipoleFieldB(12.7 * (std::cos(th) * u + std::sin(th) * v), p);
    if (k < n) s += b * b.transpose();
    if (k > 0) sense += prev.cross(b);
    prev = b;
  }
  Eigen::SelfAdjointEigenSolver<Mat3> es(s);
  Vec3 nrm = es.eigenvectors().col(0);
  return nrm.dot(sense) >= 0.0 ? nrm : Vec3(-nrm);
}

TEST(AxisMap, RoundTripsOnRandomPoses) {
  std::mt19937 g(11);
  for (int i = 0; i < 2000; ++i) {
    const Vec3 p = 0.125 * randomUnit(g), w = randomUnit(g);
    EXPECT_LT((fieldAxisFromActuatorAxis(actuatorAxisFromFieldAxis(w, p), p) - w).norm(), 1e-9);
    EXPECT_LT((actuatorAxisFromFieldAxis(fieldAxisFromActuatorAxis(w, p), p) - w).norm(), 1e-9);
    EXPECT_LT((dipoleMatrixInverse(p) * dipoleMatrix(p) - Mat3::Identity()).norm(), 1e-12);  // eq 24
    // Appendix A: p, w_h, w_a coplanar.
    const Vec3 wh = fieldAxisFromActuatorAxis(w, p);
    EXPECT_LT(std::abs(p.normalized().dot(wh.cross(w))), 1e-12);
  }
}

TEST(AxisMap, ForwardMatchesBruteForceSampling) {
  std::mt19937 g(12);
  for (int i = 0; i < 200; ++i) {
    const Vec3 p = (0.05 + 0.1 * (i % 7) / 7.0) * randomUnit(g), w_a = randomUnit(g);
    const Vec3 wh = fieldAxisFromActuatorAxis(w_a, p);
    EXPECT_LT((sampledFieldAxis(w_a, p) - wh).norm(), 1e-9) << "pose " << i;
  }
}

TEST(AxisMap, AxialAndRadialPositions) {
  const Vec3 w_a = Vec3(1.0, 2.0, -0.5).normalized();
  // Axial (p ∥ w_a): field turns with the magnet. Radial (p ⟂ w_a): opposite sense (ch.4 sec. III-A).
  EXPECT_LT((fieldAxisFromActuatorAxis(w_a, 0.1 * w_a) - w_a).norm(), 1e-14);
  EXPECT_LT((fieldAxisFromActuatorAxis(w_a, -0.1 * w_a) - w_a).norm(), 1e-14);
  const Vec3 radial = 0.1 * w_a.unitOrthogonal();
  EXPECT_LT((fieldAxisFromActuatorAxis(w_a, radial) + w_a).norm(), 1e-14);
  EXPECT_LT((sampledFieldAxis(w_a, radial) + w_a).norm(), 1e-9);
}

TEST(AxisMap, SeedFig6Poses) {
  const Vec3 wh(0.0, -1.0, 0.0);
  // Fig.6(a) radial: w_a ∥ y.
  EXPECT_LT((actuatorAxisFromFieldAxis(wh, Vec3(0, 0, -0.125)) - Vec3(0, 1, 0)).norm(), 1e-12);
  // Fig.6(b) p = [0, -72.2, -102] mm: eq 5 gives w_a = [0, 0, -1] (the text's "[0, 0, 1]" is a sign typo;
  // sec. III-B pairs this pose, p_1, with [0, 0, -1]). The printed p is rounded to 0.1 mm -> 1e-3 tolerance.
  EXPECT_LT((actuatorAxisFromFieldAxis(wh, Vec3(0, -0.0722, -0.102)) - Vec3(0, 0, -1)).norm(), 1e-3);
  // Fig.6(c) p = [0, 72.2, -102] mm: w_a = [0, 0, 1].
  EXPECT_LT((actuatorAxisFromFieldAxis(wh, Vec3(0, 0.0722, -0.102)) - Vec3(0, 0, 1)).norm(), 1e-3);
}

TEST(AxisMap, SeedFig5Poses) {
  // With w_a = x (the pose equivalent to fig.6(b) that the text cites): p1 = [0,100,0] mm is radial (w_h = -x);
  // p2 = [81.61, 57.79, 0] mm is the magic-angle direction (p̂·w_a = sqrt(2/3)) where w_h ⟂ w_a (w_h = y).
  const Vec3 w_a = Vec3::UnitX();
  EXPECT_LT((fieldAxisFromActuatorAxis(w_a, Vec3(0, 0.1, 0)) + w_a).norm(), 1e-14);
  const Vec3 wh2 = fieldAxisFromActuatorAxis(w_a, Vec3(0.08161, 0.05779, 0));
  EXPECT_LT(std::acos(std::min(1.0, wh2.dot(Vec3::UnitY()))), 0.002);  // < 0.12° (printed rounding)
}

}  // namespace
}  // namespace rotamag::magnet
