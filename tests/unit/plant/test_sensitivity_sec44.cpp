// Seed ch.2 sec.4.4: "... commanding the swimmer to obtain a velocity of 30 deg above horizontal at 0.1 mm/s (as is
// the case shown in Fig. 7a) shows that altering the parameters d11 and d22 (near the values obtained in Section
// 4.3) by overpredicting viscosity by 15% induces the microrobot to swim at an angle 10% less than desired above
// horizontal and with magnitude 17% less than desired. Underpredicting viscosity by 15% causes the microrobot to
// swim at an angle 10% more than desired above horizontal with magnitude 23% greater than desired."
//
// Reproduced (i) algebraically: the planner solves eq 54 with d11, d22 scaled by eta_true/eta_planner
// (eta_planner = 1.15 / 0.85 eta_true; E does not depend on eta), the true swimmer follows eq 54 with sec.4.3's
// d11 = 1/0.42, d22 = 1/4.4, e11 = 3.9e-5/0.42 and W = 8.7e-5 N; and (ii) in the plant simulator, open loop and
// DDS-free, with the measured swimmer (devices/swimmer_measured.yaml) under the seed's assumptions (f = m g =
// 8.7e-5 N, no buoyancy). "Angle 10% less" is per cent of the commanded 30 deg (fig.7's caption counts the same
// way: 20 deg for 30 deg is "33% error in direction"). Acceptance: within 2 points of the seed's figures.
// docs/physics.md, "Sensitivity to the planner's viscosity (ch. 2 sec. 4.4)"; the table: rotamag-sensitivity.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "sensitivity_sec44.h"

namespace rotamag::sensitivity {
namespace {

constexpr double kTolerancePoints = 2.0;  // the acceptance of issue 8

// Eq 54 in the vertical plane of the command, written out here independently of rotamag::solveHelicalVelocity /
// helicalVelocity (x horizontal, z up, f = (0, -W)). Returns (elevation change %, speed change %).
struct Change {
  double elevation_pct;
  double speed_pct;
};

Change eq54ByHand(double d11, double d22, double e11, double weight, double viscosity_ratio) {
  const double el = 30.0 * kPi / 180.0, speed = 1e-4;
  const double vx = speed * std::cos(el), vz = speed * std::sin(el);
  // Planner: u = v - d22' f is parallel to x~; Omega = (|u| - (d11' - d22') f.x~) / e11.
  const double p11 = d11 / viscosity_ratio, p22 = d22 / viscosity_ratio;
  const double ux = vx, uz = vz + p22 * weight;
  const double un = std::hypot(ux, uz);
  const double ax = ux / un, az = uz / un;  // x~ (Omega > 0 here: climbing)
  const double omega = (un + (p11 - p22) * weight * az) / e11;
  EXPECT_GT(omega, 0.0);
  // Truth: v = d11 (f.x~) x~ + d22 (f - (f.x~) x~) + e11 Omega x~ with f.x~ = -W az.
  const double fx = -weight * az;
  const double wx = d11 * fx * ax + d22 * (0.0 - fx * ax) + e11 * omega * ax;
  const double wz = d11 * fx * az + d22 * (-weight - fx * az) + e11 * omega * az;
  const double el_true = std::atan2(wz, wx);
  return {(el_true / el - 1.0) * 100.0, (std::hypot(wx, wz) / speed - 1.0) * 100.0};
}

TEST(SensitivitySec44, AlgebraReproducesTheSeedFigures) {
  const double d11 = 1.0 / 0.42, d22 = 1.0 / 4.4, e11 = 3.9e-5 / 0.42, w = 8.7e-5;
  for (const SeedFigure& seed : {kSeedOver, kSeedUnder}) {
    const Change c = eq54ByHand(d11, d22, e11, w, seed.viscosity_ratio);
    std::cout << "eta_planner/eta_true " << seed.viscosity_ratio << ": elevation " << c.elevation_pct << " % (seed "
              << seed.elevation_pct << "), speed " << c.speed_pct << " % (seed " << seed.speed_pct << ")\n";
    EXPECT_NEAR(c.elevation_pct, seed.elevation_pct, kTolerancePoints);
    EXPECT_NEAR(c.speed_pct, seed.speed_pct, kTolerancePoints);
    // The library's solver and forward model (used by the table) give the same numbers.
    const Achieved a = algebraic(seedMobility(), kSeedWeight, seed.viscosity_ratio);
    EXPECT_NEAR(a.elevationChangePct(), c.elevation_pct, 1e-9);
    EXPECT_NEAR(a.speedChangePct(), c.speed_pct, 1e-9);
  }
  // With the seed's rounded d11 = 2.4, d22 = 0.23, e11 = 9.3e-5 the figures hold as well.
  for (const SeedFigure& seed : {kSeedOver, kSeedUnder}) {
    const Change c = eq54ByHand(2.4, 0.23, 9.3e-5, w, seed.viscosity_ratio);
    EXPECT_NEAR(c.elevation_pct, seed.elevation_pct, kTolerancePoints);
    EXPECT_NEAR(c.speed_pct, seed.speed_pct, kTolerancePoints);
  }
  // e11 does not enter: x~ is parallel to v - d22' f and e11 Omega is fixed by the planner's d's, so the 2.23 Hz
  // reading of the hover (e11 = 6.21e-6/0.42 m, devices/swimmer_measured_hz.yaml) gives the same figures.
  for (const SeedFigure& seed : {kSeedOver, kSeedUnder}) {
    const Change rad = eq54ByHand(d11, d22, e11, w, seed.viscosity_ratio);
    const Change hz = eq54ByHand(d11, d22, (w / (2 * kPi * 2.23)) / 0.42, w, seed.viscosity_ratio);
    EXPECT_NEAR(hz.elevation_pct, rad.elevation_pct, 1e-9);
    EXPECT_NEAR(hz.speed_pct, rad.speed_pct, 1e-9);
  }
  // The right viscosity flies the command exactly (eq 54 both ways).
  const Change ok = eq54ByHand(d11, d22, e11, w, 1.0);
  EXPECT_NEAR(ok.elevation_pct, 0.0, 1e-9);
  EXPECT_NEAR(ok.speed_pct, 0.0, 1e-9);
}

// The other readings of the passage do not reproduce it, so the reading above is the seed's: (a) "10%" as ten
// points of elevation (20 deg / 40 deg) is far off; (b) the planner keeping sec.4.3's d's while the truth has
// d x 1.15 (true viscosity 1/1.15 of the planner's) misses the elevation by more than 2 points.
TEST(SensitivitySec44, OtherReadingsOfThePassageDoNotFit) {
  const double d11 = 1.0 / 0.42, d22 = 1.0 / 4.4, e11 = 3.9e-5 / 0.42, w = 8.7e-5;
  const Change over = eq54ByHand(d11, d22, e11, w, 1.15);
  const double points = 30.0 * over.elevation_pct / 100.0;  // change in degrees
  EXPECT_GT(std::abs(points - (-10.0)), 5.0);
  // (b): planner d = d_true / 1.15 scaled the other way round: truth d x 1.15, planner sec.4.3's.
  const Change swapped = eq54ByHand(d11 * 1.15, d22 * 1.15, e11, w, 1.15);
  EXPECT_GT(std::abs(swapped.elevation_pct - kSeedOver.elevation_pct), kTolerancePoints);
}

// (ii) The plant, seed's assumptions: measured swimmer, W = m g = 8.7e-5 N with no buoyancy, 8 mT rotating field
// about the planner's x~ at its Omega, mean velocity over whole periods after the transient.
TEST(SensitivitySec44, PlantWithoutBuoyancyReproducesTheSeedFigures) {
  const plant::DeviceSpec spec = plant::loadDeviceSpec(configPath("devices/swimmer_measured.yaml"));
  ASSERT_EQ(spec.resistance_model, plant::ResistanceModel::kMeasured);
  const plant::PlantConfig cfg = plantWith(spec, false);
  const HelicalMobility planner_truth = seedMobility();
  for (const SeedFigure& seed : {kSeedOver, kSeedUnder}) {
    const HelicalVelocitySolution s = solveHelicalVelocity(commandVelocity(), gravityDirection(), kSeedWeight,
                                                           plannerMobility(planner_truth, seed.viscosity_ratio));
    const OpenLoopRun run = runOpenLoop(cfg, s.axis, s.omega, kFieldMagnitude, 2.0, 2);
    const Achieved a = run.achieved();
    const Change hand = eq54ByHand(1.0 / 0.42, 1.0 / 4.4, 3.9e-5 / 0.42, 8.7e-5, seed.viscosity_ratio);
    std::cout << "plant, eta_planner/eta_true " << seed.viscosity_ratio << ": Omega " << s.omega << " rad/s, spin "
              << run.spin_rate << ", elevation " << a.elevation_deg << " deg (" << a.elevationChangePct()
              << " %, seed " << seed.elevation_pct << "), speed " << a.speed * 1e3 << " mm/s (" << a.speedChangePct()
              << " %, seed " << seed.speed_pct << "), axis error max " << run.max_axis_error * 180 / kPi << " deg\n";
    EXPECT_NEAR(run.net_weight, 8.7e-5, 1e-12);
    EXPECT_NEAR(run.spin_rate, s.omega, 1e-3 * s.omega);  // synchronous
    EXPECT_LT(run.max_axis_error, 5.0 * kPi / 180.0);    // stable (seed sec.5 (ii))
    EXPECT_NEAR(a.elevationChangePct(), seed.elevation_pct, kTolerancePoints);
    EXPECT_NEAR(a.speedChangePct(), seed.speed_pct, kTolerancePoints);
    // and the plant follows eq 54 (the 6x6 measured matrix, the exact coil field) to well under a point.
    EXPECT_NEAR(a.elevationChangePct(), hand.elevation_pct, 0.5);
    EXPECT_NEAR(a.speedChangePct(), hand.speed_pct, 0.5);
  }
}

// The same in the plant with the other reading of the hover (b11 = -6.21e-6 N s, Omega ~ 14-17 rad/s here).
TEST(SensitivitySec44, PlantWithTheHzReadingGivesTheSameFigures) {
  const plant::DeviceSpec spec = plant::loadDeviceSpec(configPath("devices/swimmer_measured_hz.yaml"));
  const plant::PlantConfig cfg = plantWith(spec, false);
  const HelicalMobility truth = HelicalMobility::fromResistance(spec.measured.a11, spec.measured.a22, spec.measured.b11);
  ASSERT_LT(truth.e11, 0.2 * seedMobility().e11);
  for (const SeedFigure& seed : {kSeedOver, kSeedUnder}) {
    const HelicalVelocitySolution s = solveHelicalVelocity(commandVelocity(), gravityDirection(), kSeedWeight,
                                                           plannerMobility(truth, seed.viscosity_ratio));
    const OpenLoopRun run = runOpenLoop(cfg, s.axis, s.omega, kFieldMagnitude, 2.0, 2);
    const Achieved a = run.achieved();
    std::cout << "plant (2.23 Hz reading), eta_planner/eta_true " << seed.viscosity_ratio << ": Omega " << s.omega
              << " rad/s, elevation " << a.elevationChangePct() << " %, speed " << a.speedChangePct() << " %\n";
    EXPECT_NEAR(run.spin_rate, s.omega, 1e-3 * s.omega);
    EXPECT_NEAR(a.elevationChangePct(), seed.elevation_pct, kTolerancePoints);
    EXPECT_NEAR(a.speedChangePct(), seed.speed_pct, kTolerancePoints);
  }
}

// With buoyancy (plant.yaml's 1360 kg/m^3: net weight 6.98e-5 N) and the planner told that net weight, the same
// viscosity errors cost less (eq 54's gravity terms are d W): the plant follows eq 54 with the net weight.
TEST(SensitivitySec44, PlantWithBuoyancyFollowsEq54WithTheNetWeight) {
  const plant::DeviceSpec spec = plant::loadDeviceSpec(configPath("devices/swimmer_measured.yaml"));
  const plant::PlantConfig cfg = plantWith(spec, true);
  const double w_net = (spec.mass - cfg.fluid.density * spec.volume) * cfg.gravity.norm();
  ASSERT_LT(w_net, 0.85 * kSeedWeight);
  const SeedFigure seed = kSeedOver;
  const HelicalVelocitySolution s = solveHelicalVelocity(commandVelocity(), gravityDirection(), w_net,
                                                         plannerMobility(seedMobility(), seed.viscosity_ratio));
  const OpenLoopRun run = runOpenLoop(cfg, s.axis, s.omega, kFieldMagnitude, 2.0, 2);
  const Achieved a = run.achieved();
  const Change hand = eq54ByHand(1.0 / 0.42, 1.0 / 4.4, 3.9e-5 / 0.42, w_net, seed.viscosity_ratio);
  std::cout << "plant with buoyancy (W " << w_net << " N), eta_planner/eta_true 1.15: elevation "
            << a.elevationChangePct() << " %, speed " << a.speedChangePct() << " % (eq 54: " << hand.elevation_pct
            << " %, " << hand.speed_pct << " %)\n";
  EXPECT_NEAR(run.net_weight, w_net, 1e-12);
  EXPECT_NEAR(a.elevationChangePct(), hand.elevation_pct, 0.5);
  EXPECT_NEAR(a.speedChangePct(), hand.speed_pct, 0.5);
  // Smaller than without buoyancy.
  EXPECT_LT(std::abs(a.speedChangePct()), std::abs(seed.speed_pct));
}

}  // namespace
}  // namespace rotamag::sensitivity
