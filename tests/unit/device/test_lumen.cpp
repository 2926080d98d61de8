// The lumen's centreline geometry (seed ch.4 sec.III: a 22.2 mm bore, straight and curved): closest point, tangent,
// distance to the wall against hand-computed points, the straight continuations beyond the ends, and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "rotamag/device/lumen.h"

namespace rotamag::device {
namespace {

constexpr double kBore = 11.1e-3;  // bore radius of the seed's 22.2 mm lumen [m]

void expectVec(const Vec3& got, const Vec3& want, double tol) {
  EXPECT_LT((got - want).norm(), tol) << "got " << got.transpose() << " want " << want.transpose();
}

TEST(Lumen, StraightPolylineAlongMinusY) {
  const Lumen l = Lumen::polyline({Vec3(0, 0.15, 0), Vec3(0, -0.15, 0)}, kBore);
  EXPECT_DOUBLE_EQ(l.length(), 0.3);
  const LumenPoint p = l.closest(Vec3(0.003, 0.05, -0.004));
  EXPECT_NEAR(p.s, 0.10, 1e-15);
  expectVec(p.centre, Vec3(0, 0.05, 0), 1e-15);
  expectVec(p.tangent, Vec3(0, -1, 0), 1e-15);
  EXPECT_NEAR(p.distance, 5e-3, 1e-15);  // 3-4-5
  EXPECT_NEAR(p.wall_distance, kBore - 5e-3, 1e-15);
  EXPECT_NEAR(l.wallDistance(Vec3(0, 0, -0.02)), kBore - 0.02, 1e-15);  // outside the bore: negative
}

TEST(Lumen, PolylineWithAKinkAndStraightContinuations) {
  const Lumen l = Lumen::polyline({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0)}, 0.05);
  EXPECT_DOUBLE_EQ(l.length(), 2.0);
  LumenPoint p = l.closest(Vec3(0.5, 0.2, 0));  // beside the first segment
  EXPECT_NEAR(p.s, 0.5, 1e-15);
  EXPECT_NEAR(p.distance, 0.2, 1e-15);
  expectVec(p.tangent, Vec3(1, 0, 0), 1e-15);
  p = l.closest(Vec3(0.8, 0.5, 0));  // beside the second: (1, 0.5) at 0.2, nearer than the first segment (0.5)
  EXPECT_NEAR(p.s, 1.5, 1e-15);
  EXPECT_NEAR(p.distance, 0.2, 1e-15);
  expectVec(p.tangent, Vec3(0, 1, 0), 1e-15);
  p = l.closest(Vec3(1.3, -0.3, 0));  // outside the corner: the vertex itself
  expectVec(p.centre, Vec3(1, 0, 0), 1e-15);
  EXPECT_NEAR(p.distance, std::sqrt(0.18), 1e-15);
  p = l.closest(Vec3(-0.5, 0.1, 0));  // before the start: the first segment continued
  EXPECT_NEAR(p.s, -0.5, 1e-15);
  EXPECT_NEAR(p.distance, 0.1, 1e-15);
  p = l.closest(Vec3(1.0, 1.4, 0.2));  // past the end
  EXPECT_NEAR(p.s, 2.4, 1e-15);
  EXPECT_NEAR(p.distance, 0.2, 1e-15);
  expectVec(l.pointAt(1.25), Vec3(1, 0.25, 0), 1e-15);
  expectVec(l.tangentAt(1.25), Vec3(0, 1, 0), 1e-15);
}

TEST(Lumen, ArcClosestPointTangentAndEnds) {
  const double rho = 0.2, sweep = kPi / 2;
  const Vec3 c(-0.2, 0, 0);
  const Lumen l = Lumen::arc(c, rho, Vec3(0, 0, 1), Vec3(1, 0, 0), sweep, kBore);
  EXPECT_NEAR(l.length(), rho * sweep, 1e-15);
  expectVec(l.pointAt(0.0), Vec3::Zero(), 1e-15);
  expectVec(l.tangentAt(0.0), Vec3(0, 1, 0), 1e-15);
  // 30 degrees in, 5 mm outside the centreline radially and 3 mm up.
  const double phi = kPi / 6;
  const Vec3 radial(std::cos(phi), std::sin(phi), 0);
  const LumenPoint p = l.closest(c + (rho + 5e-3) * radial + Vec3(0, 0, 3e-3));
  EXPECT_NEAR(p.s, rho * phi, 1e-14);
  expectVec(p.centre, c + rho * radial, 1e-14);
  expectVec(p.tangent, Vec3(-std::sin(phi), std::cos(phi), 0), 1e-14);
  EXPECT_NEAR(p.distance, std::hypot(5e-3, 3e-3), 1e-14);
  // The tangent is d(pointAt)/ds (central differences).
  for (double s : {0.01, 0.1, 0.2, 0.3}) {
    const double h = 1e-6;
    expectVec(l.tangentAt(s), (l.pointAt(s + h) - l.pointAt(s - h)) / (2 * h), 1e-8);
  }
  // Before the start: the straight continuation along +y.
  LumenPoint q = l.closest(Vec3(0.001, -0.05, 0));
  EXPECT_NEAR(q.s, -0.05, 1e-15);
  EXPECT_NEAR(q.distance, 0.001, 1e-15);
  // Past the end (-0.2, 0.2, 0), tangent -x.
  q = l.closest(Vec3(-0.3, 0.203, 0));
  EXPECT_NEAR(q.s, l.length() + 0.1, 1e-14);
  expectVec(q.tangent, Vec3(-1, 0, 0), 1e-14);
  EXPECT_NEAR(q.distance, 0.003, 1e-14);
}

TEST(Lumen, BadGeometryIsRejected) {
  EXPECT_THROW(Lumen::polyline({Vec3::Zero()}, kBore), std::invalid_argument);
  EXPECT_THROW(Lumen::polyline({Vec3::Zero(), Vec3::Zero()}, kBore), std::invalid_argument);
  EXPECT_THROW(Lumen::polyline({Vec3::Zero(), Vec3::UnitX()}, 0.0), std::invalid_argument);
  EXPECT_THROW(Lumen::arc(Vec3::Zero(), 0.01, Vec3::UnitZ(), Vec3::UnitX(), 1.0, kBore), std::invalid_argument);
  EXPECT_THROW(Lumen::arc(Vec3::Zero(), 0.2, Vec3::UnitZ(), Vec3::UnitZ(), 1.0, kBore), std::invalid_argument);
  EXPECT_THROW(Lumen::arc(Vec3::Zero(), 0.2, Vec3::UnitZ(), Vec3::UnitX(), 7.0, kBore), std::invalid_argument);
  EXPECT_THROW(Lumen::arc(Vec3::Zero(), 0.2, Vec3::Zero(), Vec3::UnitX(), 1.0, kBore), std::invalid_argument);
}

}  // namespace
}  // namespace rotamag::device
