// The simulated amplifiers play a streamed coil command (docs/drive.md "Streamed output", idl/coil.idl
// CoilCommand.schedule): the references follow the schedule between its samples (checked against the sampled
// function itself), the coil currents follow the references at the current-loop bandwidth, and past the schedule's
// end every channel ramps linearly to 0 A over the safe ramp time, flagged kFaultCommandExpired.
#include <gtest/gtest.h>

#include <cmath>

#include "plant_test_util.h"

namespace rotamag::plant {
namespace {

constexpr double kOmega = 60.0;  // [rad/s]
constexpr double kPeriod = 1e-3;
constexpr int kSamples = 121;    // 120 ms
const double kAmp[3] = {3.0, -2.0, 1.5};

double ref(double t, int c) { return kAmp[c] * std::sin(kOmega * t + c); }
double refRate(double t, int c) { return kAmp[c] * kOmega * std::cos(kOmega * t + c); }

drive::OutputSchedule sineSchedule(double t0) {
  drive::OutputSchedule s;
  s.period = kPeriod;
  s.count = kSamples;
  for (int j = 0; j < kSamples; ++j) {
    s.samples[j].count = 3;
    for (int c = 0; c < 3; ++c) {
      s.samples[j].value[c] = ref(t0 + j * kPeriod, c);
      s.samples[j].rate[c] = refRate(t0 + j * kPeriod, c);
    }
  }
  return s;
}

TEST(StreamedCoilCommand, AmplifiersPlayTheScheduleThenRampToZero) {
  const PlantModel model(testing::seedPlant());
  PlantSimulator sim(model);
  const double ramp = 0.02;
  sim.setCommandSchedule(sineSchedule(0.0), ramp, true);
  ASSERT_TRUE(sim.playingSchedule());
  double worst_ref = 0, worst_i = 0;
  while (sim.time() < (kSamples - 1) * kPeriod - 1e-9) {
    sim.step();
    const double t = sim.time();
    const Vec3 r = sim.currentReferences();
    for (int c = 0; c < 3; ++c) {
      // Cubic Hermite of a sine at h = 1 ms: error <= (omega h)^4 / 384 |A| = 3e-11 A.
      worst_ref = std::max(worst_ref, std::abs(r[c] - ref(t, c)));
      // The coils lag the reference by the current loop (2 kHz: tau = 80 us) once settled.
      if (t > 0.005) worst_i = std::max(worst_i, std::abs(sim.currents()[c] - ref(t, c)));
    }
    if (t < (kSamples - 1) * kPeriod - 1e-6) EXPECT_EQ(sim.faultFlags() & kFaultCommandExpired, 0u) << "t = " << t;
  }
  EXPECT_LT(worst_ref, 1e-9);
  // Tracking error of a first-order loop on a sine: |A| omega tau = 3 * 60 * 80e-6 = 0.014 A.
  EXPECT_LT(worst_i, 0.03);
  sim.takeFaultFlags();
  // Past the end: the references ramp from the last sample to 0 over `ramp`, flagged.
  const double end = (kSamples - 1) * kPeriod;
  const double t_ramp_mid = end + 0.5 * ramp;
  while (sim.time() < t_ramp_mid - 1e-9) sim.step();
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(sim.currentReferences()[c], ref(end, c) * (1 - (sim.time() - end) / ramp), 1e-9);
  EXPECT_NE(sim.takeFaultFlags() & kFaultCommandExpired, 0u);
  while (sim.time() < end + ramp + 0.01) sim.step();
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(sim.currentReferences()[c], 0.0);
    EXPECT_LT(std::abs(sim.currents()[c]), 1e-3);
  }
  EXPECT_NE(sim.faultFlags() & kFaultCommandExpired, 0u) << "held at 0 A, still flagged";
  EXPECT_EQ(sim.takeFaultFlags() & kFaultVoltageSaturation, 0u) << "the safe ramp must stay within the supply";
  // A new schedule resumes; a plain command replaces the schedule.
  sim.setCommandSchedule(sineSchedule(0.0), ramp, true);
  sim.step();
  EXPECT_EQ(sim.faultFlags() & kFaultCommandExpired, 0u);
  sim.setCommand(Vec3(1.0, 0, 0), Vec3::Zero(), true);
  EXPECT_FALSE(sim.playingSchedule());
  sim.step();
  EXPECT_NEAR(sim.currentReferences()[0], 1.0, 1e-12);
}

// A replacement schedule continues the played one: no CVODE restart when it matches at the switch.
TEST(StreamedCoilCommand, ContinuingScheduleDoesNotRestartTheIntegrator) {
  const PlantModel model(testing::seedPlant());
  PlantSimulator sim(model);
  sim.setCommandSchedule(sineSchedule(0.0), 0.02, true);
  sim.step();
  const long reinits = sim.stats().reinits - sim.stats().renormalisations;
  for (int k = 0; k < 50; ++k) {
    sim.setCommandSchedule(sineSchedule(sim.time()), 0.02, true);
    sim.step();
  }
  EXPECT_LE(sim.stats().reinits - sim.stats().renormalisations - reinits, 0)
      << "switches " << sim.stats().integrator_switches << " closed " << sim.stats().closed_form_steps;
}

}  // namespace
}  // namespace rotamag::plant
