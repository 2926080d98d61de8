// The simulated amplifiers' own watchdog (amplifier.command_timeout, issue 12): no coil command for the timeout ->
// outputs to 0 A even though the last command (plain, held by a DAQ; or a streamed schedule still playing) would
// keep the coils on - a frozen drive process cannot keep the field up. Off (0) the plain command is held, as before.
// The tripped currents decay at the current loop (2 kHz: tau = 80 us), checked against that first-order response.
#include <gtest/gtest.h>

#include <cmath>

#include "plant_test_util.h"

namespace rotamag::plant {
namespace {

const Vec3 kCurrent(2.0, -1.5, 1.0);  // [A]

PlantConfig plantWithTimeout(double timeout) {
  PlantConfig c = testing::seedPlant();
  c.amplifier.command_timeout = timeout;
  return c;
}

TEST(AmplifierWatchdog, OffHoldsThePlainCommand) {
  const PlantModel model(plantWithTimeout(0.0));
  PlantSimulator sim(model);
  sim.setCommand(kCurrent, Vec3::Zero(), true);
  while (sim.time() < 0.3) sim.step();
  EXPECT_LT((sim.currents() - kCurrent).norm(), 1e-3);
  EXPECT_EQ(sim.faultFlags() & kFaultAmplifierWatchdog, 0u);
}

TEST(AmplifierWatchdog, SilenceTripsToZeroAtTheTimeout) {
  const double timeout = 0.05;
  const PlantModel model(plantWithTimeout(timeout));
  PlantSimulator sim(model);
  sim.setCommand(kCurrent, Vec3::Zero(), true);
  const double t0 = sim.time();
  // Before the timeout: the command holds.
  while (sim.time() < t0 + timeout - 0.005) sim.step();
  EXPECT_LT((sim.currents() - kCurrent).norm(), 1e-3);
  EXPECT_EQ(sim.faultFlags() & kFaultAmplifierWatchdog, 0u);
  // 2 ms past it: 25 current-loop time constants, i.e. at 0 A within e^-25 of the start.
  while (sim.time() < t0 + timeout + 0.002 - 1e-9) sim.step();
  EXPECT_LT(sim.currents().norm(), 1e-6 + 1e-3 * kCurrent.norm());
  EXPECT_NE(sim.faultFlags() & kFaultAmplifierWatchdog, 0u);
  // A new command brings them back and clears the flag.
  sim.takeFaultFlags();
  sim.setCommand(kCurrent, Vec3::Zero(), true);
  for (int i = 0; i < 10; ++i) sim.step();
  EXPECT_LT((sim.currents() - kCurrent).norm(), 1e-3);
  EXPECT_EQ(sim.faultFlags() & kFaultAmplifierWatchdog, 0u);
}

// An output step that the trip cuts in two is still one step in the statistics (it was counted twice).
TEST(AmplifierWatchdog, ASplitStepCountsOnce) {
  const double timeout = 0.0505;  // inside the 51st 1 ms step
  const PlantModel model(plantWithTimeout(timeout));
  PlantSimulator sim(model);
  sim.setCommand(kCurrent, Vec3::Zero(), true);
  const long before = sim.stats().steps;
  for (int i = 0; i < 100; ++i) sim.step();
  EXPECT_NE(sim.faultFlags() & kFaultAmplifierWatchdog, 0u);  // the trip did fall inside a step
  EXPECT_EQ(sim.stats().steps - before, 100);
}

TEST(AmplifierWatchdog, TripsBeforeALongerStreamedScheduleEnds) {
  const double timeout = 0.03;
  const PlantModel model(plantWithTimeout(timeout));
  PlantSimulator sim(model);
  drive::OutputSchedule s;  // 120 ms of a constant 2 A on x
  s.period = 1e-3;
  s.count = 121;
  for (int j = 0; j < s.count; ++j) {
    s.samples[j].count = 3;
    s.samples[j].value[0] = 2.0;
  }
  sim.setCommandSchedule(s, 0.02, true);
  while (sim.time() < timeout - 0.002) sim.step();
  EXPECT_NEAR(sim.currents()[0], 2.0, 1e-3);
  while (sim.time() < timeout + 0.002) sim.step();
  EXPECT_LT(std::abs(sim.currents()[0]), 2e-3);  // the schedule would still play 2 A for 90 ms
  EXPECT_NE(sim.faultFlags() & kFaultAmplifierWatchdog, 0u);
}

}  // namespace
}  // namespace rotamag::plant
