// type rolling_sphere in a lumen (seed ch.4 fig.7, 8): rolling without slip on the bore's wall, v = r omega x n with n
// the wall's inward normal at the contact, on the bottom and on a side of the bore, and off the wall when pulled away.
#include <gtest/gtest.h>

#include <cmath>

#include "rotamag/config/device_file.h"
#include "rotamag/device/rolling_sphere.h"

namespace rotamag::device {
namespace {

constexpr double kBore = 11.1e-3;

RollingSphereModel shippedSphere() {
  return RollingSphereModel::make(loadDeviceFile(configPath("devices/rolling_sphere.yaml")), FluidConfig{},
                                  Vec3(0, 0, -kStandardGravity));
}

TEST(SphereInLumen, RollsWithoutSlipOnTheBottomOfTheBore) {
  const RollingSphereModel m = shippedSphere();
  const Lumen lumen = Lumen::polyline({Vec3(0, 0.15, 0), Vec3(0, -0.15, 0)}, kBore);
  BodyLoads l;
  l.position = Vec3(0, 0.02, -(kBore - m.radius));  // on the bottom
  l.force = m.net_weight;
  l.torque = Vec3(-1e-5, 0, 0);  // about -x: rolls towards +y on the bottom
  ASSERT_TRUE(m.onLumenWall(l, lumen));
  const Vec6 t = m.bodyTwistInLumen(l, lumen);  // R = I: body = world
  const Vec3 v = t.head<3>(), w = t.tail<3>();
  // Torque balance about the contact (written out): omega = tau_t / (c_r + c_t r^2), v = r omega x (+z).
  const double w_expected = -1e-5 / (m.c_rotation + m.c_translation * m.radius * m.radius);
  EXPECT_NEAR(w.x(), w_expected, 1e-12 * std::abs(w_expected));
  EXPECT_LT((v - m.radius * w.cross(Vec3::UnitZ())).norm(), 1e-15);
  EXPECT_GT(v.y(), 0.0);
  EXPECT_NEAR(v.norm(), m.radius * w.norm(), 1e-15);  // r omega
  // The contact point does not slide: v + omega x (-r n) = 0.
  EXPECT_LT((v + w.cross(-m.radius * Vec3::UnitZ())).norm(), 1e-15);
}

TEST(SphereInLumen, OnASideOfTheBoreTheWallNormalIsHorizontalAndItLiftsOffWhenPulledAway) {
  const RollingSphereModel m = shippedSphere();
  const Lumen lumen = Lumen::polyline({Vec3(0, 0.15, 0), Vec3(0, -0.15, 0)}, kBore);
  BodyLoads l;
  l.position = Vec3(kBore - m.radius, 0, 0);          // against the +x side
  l.force = Vec3(0.01, 0, 0);                          // pressed into it (e.g. by the magnet's pull)
  l.torque = Vec3(0, 0, 2e-5);                         // about +z: rolls along -y there (omega x n, n = -x)
  ASSERT_TRUE(m.onLumenWall(l, lumen));
  const SupportPlane s = m.lumenWallPlane(l, lumen);
  EXPECT_LT((s.normal - Vec3(-1, 0, 0)).norm(), 1e-15);
  const Vec6 t = m.bodyTwistInLumen(l, lumen);
  const Vec3 v = t.head<3>(), w = t.tail<3>();
  EXPECT_LT((v - m.radius * w.cross(s.normal)).norm(), 1e-15);
  EXPECT_LT(v.y(), 0.0);
  EXPECT_NEAR(v.x(), 0.0, 1e-15);  // neither into nor off the wall
  // Pulled away from the wall: free (Stokes) motion towards the centreline.
  l.force = Vec3(-0.01, 0, 0);
  EXPECT_FALSE(m.onLumenWall(l, lumen));
  const Vec6 f = m.bodyTwistInLumen(l, lumen);
  EXPECT_NEAR(f[0], -0.01 / m.c_translation, 1e-15);
}

}  // namespace
}  // namespace rotamag::device
