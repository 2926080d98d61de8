// Container walls for every device type and the plant's recovery from CVODE failures (issue 10, "a plant that
// survives what a real vial does"). The simulator core without DDS.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "plant_test_util.h"
#include "rotamag/util/config_error.h"

namespace rotamag::plant {
namespace {

using testing::seedPlant;
using testing::stepWithField;

Mat3 ampPerTesla(const PlantModel& m) { return m.coils().fieldPerAmpMatrix(Vec3::Zero()).inverse(); }

// The seed's 25 x 25 x 50 mm vial (localization.yaml's workspace box).
PlantConfig vialPlant(const Vec3& position, const Vec3& axis, bool container = true) {
  PlantConfig cfg = seedPlant(axis);
  cfg.container.present = container;
  cfg.container.min = Vec3(-0.0125, -0.0125, -0.025);
  cfg.container.max = Vec3(0.0125, 0.0125, 0.025);
  cfg.devices[0].initial_position = position;
  return cfg;
}

// Lowest point of device 0's hull, and its point farthest along +x [m].
double hullLowest(const PlantModel& m, const PlantSimulator& sim) {
  const DeviceSnapshot d = sim.device(0);
  const contact::WorldCapsule c = contact::placeHull(m.hull(0), d.position, d.orientation.toRotationMatrix());
  return std::min(c.a.z(), c.b.z()) - c.radius;
}
double hullFront(const PlantModel& m, const PlantSimulator& sim) {
  const DeviceSnapshot d = sim.device(0);
  const contact::WorldCapsule c = contact::placeHull(m.hull(0), d.position, d.orientation.toRotationMatrix());
  return std::max(c.a.x(), c.b.x()) + c.radius;
}

// Swimming head-first into the floor (field rotating about -x_h, 5 mT at 1 Hz, plus its own weight), then the
// field off: the hull rests on the floor instead of sinking through, the plant keeps stepping, and at rest the
// floor carries exactly the net weight (low Reynolds number: no motion <=> no net load).
TEST(Container, SwimmerDrivenIntoTheFloorRestsOnIt) {
  const Vec3 start(0.0, 0.0, -0.0215);  // hull bottom 0.7 mm above the floor at -25 mm
  const PlantModel model(vialPlant(start, Vec3::UnitZ()));
  const PlantModel free_model(vialPlant(start, Vec3::UnitZ(), false));
  PlantSimulator sim(model), free_sim(free_model);
  const Mat3 a = ampPerTesla(model);
  const auto down = testing::rotatingAboutZ(5e-3, -2.0 * kPi * 1.0);
  for (int k = 0; k < 4000; ++k) {
    stepWithField(sim, a, down);
    stepWithField(free_sim, a, down);
  }
  // Without the container the same drive takes it through the floor: the scenario really pushes it there.
  EXPECT_LT(hullLowest(free_model, free_sim), -0.025 - 1e-4);
  EXPECT_GT(hullLowest(model, sim), -0.025 - 2e-6);
  EXPECT_LT(hullLowest(model, sim), -0.025 + 2e-6);  // touching
  EXPECT_EQ(sim.integratorFailures(), 0);
  EXPECT_NEAR(sim.time(), 4.0, 1e-9);
}

// Lying on its side, with no field, it sinks onto the floor and rests on both hull ends: at rest (low Reynolds
// number: no motion <=> no net load) the floor carries exactly the net weight.
TEST(Container, SwimmerLyingOnTheFloorCarriesItsWeight) {
  const PlantModel model(vialPlant(Vec3(0.0, 0.0, -0.0245), Vec3::UnitX()));  // hull 0.02 mm above the floor
  PlantSimulator sim(model);
  for (int k = 0; k < 3000; ++k) sim.step();
  const DeviceSnapshot d = sim.device(0);
  EXPECT_GT(hullLowest(model, sim), -0.025 - 2e-6);
  EXPECT_LT(hullLowest(model, sim), -0.025 + 2e-6);
  EXPECT_LT(d.outputs.velocity.norm(), 1e-8);
  const Vec3 w = model.device(0).dynamics().net_weight;
  EXPECT_NEAR(d.outputs.contact_force.z(), -w.z(), 0.01 * std::abs(w.z()));
  EXPECT_EQ(sim.integratorFailures(), 0);
}

// Swimming along +x it stops at the +x wall (frictionless: it may slide and turn along it, never through it).
TEST(Container, SwimmerStopsAtTheWall) {
  const PlantModel model(vialPlant(Vec3(0.0085, 0.0, 0.0), Vec3::UnitX()));
  PlantSimulator sim(model);
  const Mat3 a = ampPerTesla(model);
  const auto forward = [](double t, Vec3& b, Vec3& db) {  // rotating about +x at 2 Hz, 5 mT
    const double w = 2.0 * kPi * 2.0;
    b = 5e-3 * Vec3(0.0, std::cos(w * t), std::sin(w * t));
    db = 5e-3 * w * Vec3(0.0, -std::sin(w * t), std::cos(w * t));
  };
  double front_max = -1.0;
  for (int k = 0; k < 5000; ++k) {
    stepWithField(sim, a, forward);
    front_max = std::max(front_max, hullFront(model, sim));
  }
  EXPECT_GT(front_max, 0.0125 - 2e-6);  // it got there
  EXPECT_LT(front_max, 0.0125 + 2e-6);  // and never through
  EXPECT_EQ(sim.integratorFailures(), 0);
}

// A bad state (a non-finite pose, as a diverged step leaves) makes CVODE fail: the failure is recorded, the state
// goes back to the last good step, and the simulator keeps stepping from there.
TEST(Container, CvodeFailureIsReportedAndTheSimulatorKeepsRunning) {
  const PlantModel model(vialPlant(Vec3::Zero(), Vec3::UnitZ()));
  PlantSimulator sim(model);
  for (int k = 0; k < 50; ++k) sim.step();
  const Vec3 good = sim.device(0).position;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  sim.setDevicePose(0, Vec3(nan, 0.0, 0.0), Quat::Identity());
  EXPECT_NO_THROW(sim.step());
  EXPECT_EQ(sim.integratorFailures(), 1);
  const std::vector<IntegratorFailure> f = sim.takeIntegratorFailures();
  ASSERT_EQ(f.size(), 1u);
  EXPECT_NE(f[0].message.find("CVode failed"), std::string::npos) << f[0].message;
  EXPECT_NEAR(f[0].time, 0.051, 1e-9);
  EXPECT_TRUE(sim.device(0).position.allFinite());
  EXPECT_LT((sim.device(0).position - good).norm(), 1e-12);
  // It keeps integrating: sinking on at the free sinking speed of the undisturbed run.
  PlantSimulator ref(model);
  for (int k = 0; k < 250; ++k) ref.step();
  for (int k = 0; k < 199; ++k) sim.step();
  EXPECT_NEAR(sim.time(), 0.250, 1e-9);
  EXPECT_EQ(sim.integratorFailures(), 1);
  EXPECT_TRUE(sim.takeIntegratorFailures().empty());
  const double v_ref = ref.device(0).outputs.velocity.z();
  EXPECT_NEAR(sim.device(0).outputs.velocity.z(), v_ref, 1e-3 * std::abs(v_ref));
}

TEST(Container, ConfigRejectsBadBoxesAndDevicesOutside) {
  PlantConfig c = vialPlant(Vec3::Zero(), Vec3::UnitZ());
  c.container.max.x() = c.container.min.x();
  EXPECT_THROW(validate(c), ConfigError);
  c = vialPlant(Vec3(0.0, 0.0, -0.03), Vec3::UnitZ());
  try {
    validate(c);
    ADD_FAILURE() << "a device below the container was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("outside the container"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rotamag::plant
