// Device types (common/core/rotamag/device): the registry chosen by a device file's `type:`, the helical swimmer
// behind the DeviceModel interface (dynamics, step-out, the planner-side inverse = ch.2 eq 54, camera appearance),
// and the common plant.yaml environment reader the CLI uses.
#include <gtest/gtest.h>

#include <fstream>

#include "rotamag/config/device_file.h"
#include "rotamag/config/environment_file.h"
#include "rotamag/control/velocity_control.h"
#include "rotamag/device/device_types.h"
#include "rotamag/device/helical_swimmer.h"

namespace rotamag::device {
namespace {

std::string shipped(const std::string& name) { return configPath(name); }

DeviceEnvironment seedEnvironment() { return DeviceEnvironment{}; }  // corn syrup, -z gravity

TEST(DeviceTypes, RegistryNamesAndFactories) {
  EXPECT_EQ(acceptedDeviceTypes(),
            (std::vector<std::string>{"helical_swimmer", "rolling_sphere", "threaded_capsule", "rolling_cylinder"}));
  EXPECT_EQ(acceptedDeviceTypeList(), "helical_swimmer, rolling_sphere, threaded_capsule, rolling_cylinder");
  ASSERT_NE(findDeviceType("helical_swimmer"), nullptr);
  EXPECT_EQ(findDeviceType("helical_swimmer")->type, DeviceType::kHelicalSwimmer);
  ASSERT_NE(findDeviceType("threaded_capsule"), nullptr);
  EXPECT_EQ(findDeviceType("threaded_capsule")->type, DeviceType::kThreadedCapsule);
  ASSERT_NE(findDeviceType("rolling_cylinder"), nullptr);
  EXPECT_EQ(findDeviceType("rolling_cylinder")->type, DeviceType::kRollingCylinder);
  EXPECT_STREQ(deviceTypeName(DeviceType::kHelicalSwimmer), "helical_swimmer");
}

TEST(DeviceTypes, UnregisteredTypeIsAClearErrorListingTheKnownOnes) {
  DeviceDescription d = loadDeviceFile(shipped("devices/swimmer.yaml"));
  d.type = static_cast<DeviceType>(99);  // a type the registry does not know
  try {
    makeDeviceModel(d, seedEnvironment());
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("unsupported device type (accepted: helical_swimmer, rolling_sphere, threaded_capsule, rolling_cylinder)"), std::string::npos)
        << e.what();
  }
}

TEST(DeviceTypes, FactoryBuildsTheSwimmerTheFileNames) {
  const DeviceDescription d = loadDeviceFile(shipped("devices/swimmer.yaml"));
  const std::unique_ptr<DeviceModel> m = makeDeviceModel(d, seedEnvironment());
  ASSERT_EQ(m->type(), DeviceType::kHelicalSwimmer);
  const auto& s = dynamic_cast<const HelicalSwimmerModel&>(*m);
  const HelicalSwimmerModel direct = HelicalSwimmerModel::make(d, FluidConfig{}, DeviceEnvironment{}.gravity);
  EXPECT_TRUE(m->dynamics().mobility6 == direct.mobility6);
  EXPECT_TRUE(m->dynamics().net_weight == direct.net_weight);
  EXPECT_EQ(m->deviceId(), d.device_id);
  EXPECT_EQ(&m->dynamics(), static_cast<const BodyDynamics*>(&s));
  // The magnet sits at the head, the dipole is the file's.
  EXPECT_EQ(m->dynamics().magnet_offset, Vec3(d.head_offset, 0, 0));
  EXPECT_LT((m->dynamics().dipole - d.moment * d.dipole_direction).norm(), 1e-18);
}

TEST(DeviceTypes, SwimmerInverseIsEq54AndStepOutIsLinearInTheField) {
  const DeviceDescription d = loadDeviceFile(shipped("devices/swimmer.yaml"));
  const auto m = makeDeviceModel(d, seedEnvironment());
  const auto& s = dynamic_cast<const HelicalSwimmerModel&>(*m);
  const HelicalMobility hm = s.helicalMobility();
  const double w = s.net_weight.norm();
  const Vec3 g = s.net_weight / w;
  for (const Vec3& v : {Vec3(1e-3, 0, 0), Vec3(0, 0, 5e-4), Vec3(2e-4, -3e-4, -1e-3)}) {
    const FieldRotation r = m->fieldRotationFor(v);
    const HelicalVelocitySolution ref = solveHelicalVelocity(v, g, w, hm);
    EXPECT_EQ(r.axis, ref.axis);
    EXPECT_EQ(r.omega, ref.omega);
    // Forward model (eq 54) gives the velocity back.
    EXPECT_LT((helicalVelocity(r.axis, r.omega, g, w, hm) - v).norm(), 1e-9 * v.norm());
  }
  EXPECT_NEAR(m->stepOutRate(2e-3), 2.0 * m->stepOutRate(1e-3), 1e-12 * m->stepOutRate(2e-3));
  EXPECT_DOUBLE_EQ(m->stepOutRate(1e-3), s.dipole.norm() * 1e-3 / s.effectiveAxialDrag());
}

TEST(DeviceTypes, CameraAppearanceIsTheDescriptionsGeometry) {
  const DeviceDescription d = loadDeviceFile(shipped("devices/swimmer.yaml"));
  const CameraAppearance a = makeDeviceModel(d, seedEnvironment())->appearance();
  EXPECT_EQ(a.turns, d.turns);
  EXPECT_EQ(a.helix_radius, d.helix_radius);
  EXPECT_EQ(a.pitch, d.pitch);
  EXPECT_EQ(a.filament_radius, d.filament_radius);
  EXPECT_EQ(a.head_radius, d.head_radius);
  EXPECT_EQ(a.head_offset, d.head_offset);
}

TEST(PlantEnvironment, ReadsFluidGravityAndDeviceFilesOfAPlantYaml) {
  const PlantEnvironment p = loadPlantEnvironment(shipped("plant.yaml"));
  EXPECT_EQ(p.environment.fluid.viscosity, 2.5);
  EXPECT_EQ(p.environment.fluid.density, 1360.0);
  EXPECT_EQ(p.environment.gravity, Vec3(0, 0, -9.80665));
  ASSERT_EQ(p.device_files.size(), 1u);
  EXPECT_EQ(loadDeviceFile(p.device_files[0]).device_id, loadDeviceFile(shipped("devices/swimmer.yaml")).device_id);

  const std::string bad = ::testing::TempDir() + "env_bad.yaml";
  std::ofstream(bad) << "fluid: {viscosity: -1}\ndevices: [{file: x.yaml}]\n";
  EXPECT_THROW(loadPlantEnvironment(bad), ConfigError);
}

}  // namespace
}  // namespace rotamag::device
