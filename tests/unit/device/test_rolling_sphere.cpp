// type rolling_sphere (seed ch.4 fig.4(c)): the device-file keys, the contact motion (rolling without slip,
// v = r omega x n) against the force and torque balance written out independently, lift-off, step-out and the
// planner-side inverse.
#include <gtest/gtest.h>

#include <fstream>

#include "rotamag/config/device_file.h"
#include "rotamag/device/device_types.h"
#include "rotamag/device/rolling_sphere.h"

namespace rotamag::device {
namespace {

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

DeviceDescription sphere(double r = 2e-3, double moment = 0.028, double density = 5000.0) {
  DeviceDescription d;
  d.type = DeviceType::kRollingSphere;
  d.device_id = "sphere1";
  d.sphere_radius = r;
  d.moment = moment;
  d.dipole_direction = Vec3::UnitZ();
  d.volume = 4.0 / 3.0 * kPi * r * r * r;
  d.mass = density * d.volume;
  return d;
}

SupportPlane floorAt(double z) {
  SupportPlane s;
  s.present = true;
  s.point = Vec3(0, 0, z);
  s.normal = Vec3::UnitZ();
  return s;
}

TEST(RollingSphere, RegistryAndDeviceFileKeys) {
  ASSERT_NE(findDeviceType("rolling_sphere"), nullptr);
  EXPECT_EQ(findDeviceType("rolling_sphere")->type, DeviceType::kRollingSphere);
  EXPECT_STREQ(deviceTypeName(DeviceType::kRollingSphere), "rolling_sphere");

  const DeviceDescription d = loadDeviceFile(configPath("devices/rolling_sphere.yaml"));
  EXPECT_EQ(d.type, DeviceType::kRollingSphere);
  EXPECT_EQ(d.device_id, "sphere1");
  EXPECT_DOUBLE_EQ(d.sphere_radius, 6.35e-3);
  EXPECT_NEAR(d.volume, 4.0 / 3.0 * kPi * std::pow(6.35e-3, 3), 1e-18);
  EXPECT_NEAR(d.mass, 2500.0 * d.volume, 1e-15);
  EXPECT_DOUBLE_EQ(d.moment, 0.296);
  const auto m = makeDeviceModel(d, DeviceEnvironment{});
  ASSERT_EQ(m->type(), DeviceType::kRollingSphere);
  const auto& s = dynamic_cast<const RollingSphereModel&>(*m);
  const double eta = FluidConfig{}.viscosity, r = d.sphere_radius;
  EXPECT_NEAR(s.c_translation, 6 * kPi * eta * r, 1e-15);
  EXPECT_NEAR(s.c_rotation, 8 * kPi * eta * r * r * r, 1e-18);
  EXPECT_NEAR(s.c_rolling, 14 * kPi * eta * r * r * r, 1e-18);
  EXPECT_NEAR((s.net_weight - (d.mass - 1360.0 * d.volume) * Vec3(0, 0, -kStandardGravity)).norm(), 0.0, 1e-15);
  EXPECT_EQ(m->appearance().head_radius, r);
  EXPECT_EQ(m->appearance().turns, 0.0);

  // Keys of the type only, mass xor density, drag factors > 0.
  const std::string base = "type: rolling_sphere\ndevice_id: s\nsphere: {radius: 1e-3}\nmagnet: {moment: 0.01}\n";
  const std::string helix = writeTemp("sph_helix.yaml", base + "density: 3000\nhelix: {turns: 1}\n");
  EXPECT_NE(errorOf([&] { loadDeviceFile(helix); }).find(":6: helix: unknown key"), std::string::npos)
      << errorOf([&] { loadDeviceFile(helix); });
  const std::string both = writeTemp("sph_both.yaml", base + "density: 3000\nmass: 1e-5\n");
  EXPECT_NE(errorOf([&] { loadDeviceFile(both); }).find("either 'mass'"), std::string::npos);
  const std::string neither = writeTemp("sph_neither.yaml", base);
  EXPECT_NE(errorOf([&] { loadDeviceFile(neither); }).find("either 'mass'"), std::string::npos);
  const std::string drag = writeTemp("sph_drag.yaml", base + "mass: 1e-5\ndrag: {rotation_factor: -1}\n");
  EXPECT_NE(errorOf([&] { loadDeviceFile(drag); }).find("drag.rotation_factor"), std::string::npos);
  const std::string no_radius = writeTemp("sph_r.yaml", "type: rolling_sphere\ndevice_id: s\nmagnet: {moment: 1}\n"
                                                        "mass: 1\n");
  EXPECT_NE(errorOf([&] { loadDeviceFile(no_radius); }).find("sphere"), std::string::npos);
  const DeviceDescription f = loadDeviceFile(writeTemp("sph_ok.yaml", base + "mass: 1e-5\ndrag: {translation_factor: 2}\n"));
  EXPECT_EQ(f.mass, 1e-5);
  EXPECT_EQ(f.translation_drag_factor, 2.0);
  EXPECT_EQ(f.rotation_drag_factor, 1.0);
}

// The contact branch against the balance equations of a sphere on a plane, written out: unknown contact force
// f_c at the contact point c - r n, no slip v + omega x (-r n) = 0, v . n = 0:
//   F + f_c - c_t v = 0,   tau + (-r n) x f_c - c_r omega = 0.
TEST(RollingSphere, ContactMotionSatisfiesForceTorqueBalanceAndNoSlip) {
  const RollingSphereModel s = RollingSphereModel::make(sphere(), FluidConfig{}, Vec3(0, 0, -kStandardGravity));
  const double r = s.radius;
  BodyLoads l;
  l.position = Vec3(0.01, -0.02, r);  // touching the floor z = 0
  l.force = s.net_weight + Vec3(3e-5, -1e-5, 2e-5);  // pressed (weight ~1.2e-3 N dominates)
  l.torque = Vec3(2e-7, 5e-7, -3e-7);
  const SupportPlane floor = floorAt(0.0);
  ASSERT_TRUE(s.onSupport(l, floor));
  Vec3 v, w;
  s.worldTwist(l, floor, v, w);
  const Vec3 n = floor.normal;
  EXPECT_NEAR(v.dot(n), 0.0, 1e-18);
  EXPECT_LT((v + w.cross(-r * n)).norm(), 1e-15 * (1 + v.norm()));  // contact point at rest
  const Vec3 f_c = s.c_translation * v - l.force;                    // from the force balance
  const Vec3 torque_residual = l.torque + (-r * n).cross(f_c) - s.c_rotation * w;
  EXPECT_LT(torque_residual.norm(), 1e-12 * l.torque.norm()) << torque_residual.transpose();
  EXPECT_GT(f_c.dot(n), 0.0);  // the floor pushes (normal force > 0)

  // Pure torque about a horizontal axis: omega = tau / (c_r + c_t r^2) = tau / (14 pi eta r^3), v = r omega x n.
  l.force = s.net_weight;
  l.torque = Vec3(0, 1e-6, 0);
  s.worldTwist(l, floor, v, w);
  const double eta = FluidConfig{}.viscosity;
  EXPECT_NEAR(w.y(), 1e-6 / (14 * kPi * eta * r * r * r), 1e-12);
  EXPECT_NEAR(v.x(), r * w.y(), 1e-15);  // +y rotation on a floor below rolls towards +x
  EXPECT_NEAR(v.y(), 0.0, 1e-18);
  // Spin about the normal: no contact couple, no translation.
  l.torque = Vec3(0, 0, 1e-6);
  s.worldTwist(l, floor, v, w);
  EXPECT_NEAR(w.z(), 1e-6 / s.c_rotation, 1e-12);
  EXPECT_LT(v.norm(), 1e-18);

  // Pulled off the floor (net force up), or above it: a free sphere, v = F / c_t, omega = tau / c_r.
  l.force = Vec3(0, 0, 1e-4);
  l.torque = Vec3(0, 1e-6, 0);
  EXPECT_FALSE(s.onSupport(l, floor));
  s.worldTwist(l, floor, v, w);
  EXPECT_LT((v - l.force / s.c_translation).norm(), 1e-15);
  EXPECT_LT((w - l.torque / s.c_rotation).norm(), 1e-12);
  l.force = s.net_weight;
  l.position.z() = r + 1e-6;
  EXPECT_FALSE(s.onSupport(l, floor));
  // Slightly inside the floor: pushed back out at the relaxation rate.
  l.position.z() = r - 1e-9;
  s.worldTwist(l, floor, v, w);
  EXPECT_NEAR(v.z(), RollingSphereModel::kPenetrationRelaxation * 1e-9, 1e-15);
}

TEST(RollingSphere, StepOutIsTheRollingDragAndTheInverseRollsTheWayAsked) {
  const RollingSphereModel s = RollingSphereModel::make(sphere(), FluidConfig{}, Vec3(0, 0, -kStandardGravity));
  const double B = 0.4e-3;
  EXPECT_NEAR(s.stepOutRate(B), 0.028 * B / (14 * kPi * 2.5 * 8e-9), 1e-9);
  EXPECT_NEAR(s.freeStepOutRate(B) / s.stepOutRate(B), 14.0 / 8.0, 1e-12);
  // Desired 1 mm/s along (1, 1, 0)/sqrt 2: axis n x v^, rate |v| / r; a torque along it rolls that way.
  const Vec3 want = 1e-3 * Vec3(1, 1, 0).normalized();
  const FieldRotation f = s.fieldRotationFor(want + Vec3(0, 0, 5e-4));  // the vertical part is ignored
  EXPECT_LT((f.axis - Vec3(-1, 1, 0).normalized()).norm(), 1e-12);
  EXPECT_NEAR(f.omega, 1e-3 / s.radius, 1e-12);
  BodyLoads l;
  l.position = Vec3(0, 0, s.radius);
  l.force = s.net_weight;
  l.torque = s.c_rolling * f.omega * f.axis;
  Vec3 v, w;
  s.worldTwist(l, floorAt(0.0), v, w);
  EXPECT_LT((v - want).norm(), 1e-15);
  EXPECT_TRUE(s.fieldRotationFor(Vec3::Zero()).axis_arbitrary);
}

}  // namespace
}  // namespace rotamag::device
