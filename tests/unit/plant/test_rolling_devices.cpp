// The rolling devices of seed ch.3 (fig.4-5) in the plant: step-out emerges from the magnetic torque against each
// device's rotational drag. Acceptance (issue 10): the plant's mean rotation vs eq 5 with the step-out from the
// body's own parameters, mu0 |m| |H| / c, within 1 % at 0.5-0.9 and 1.1-3 x step-out; the N42 / N52 step-outs
// at 8 mT are the seed's 2.75 / 3.88 Hz within 1 %.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "plant_test_util.h"
#include "rotamag/device/rolling_cylinder.h"
#include "rotamag/stepout/mean_rotation.h"

namespace rotamag::plant {
namespace {

constexpr double kField = 8e-3;  // |B| = mu0 |h| [T] (seed ch.3 fig.4)

// plant_rolling_pair.yaml with only device `k`, interaction off (one body, as eq 5 assumes).
PlantConfig singleDevice(int k) {
  PlantConfig cfg = loadPlantConfig(configPath("plant_rolling_pair.yaml"));
  DevicePlacement d = cfg.devices[static_cast<std::size_t>(k)];
  d.initial_position.y() = 0.0;
  cfg.devices = {d};
  cfg.interaction.magnetic = false;
  return cfg;
}

struct RollRun {
  double mean_rate = 0.0;   // [rad/s] about the roll axis (+y)
  double mean_field = 0.0;  // |B| at the magnet [T]
  int slips = 0;
  double travel = 0.0;      // along +x [m]
  double travel_late = 0.0; // along +x over the last half of the run [m]
};

// Field of kField rotating about +y at `rate` at the device's start (the coil model's matrix there); the roll
// angle psi of the dipole in the x-z plane, the lag alpha = phi - psi. Above step-out the mean is taken between
// the first and the last slip after `settle` (whole slip cycles); locked, over the last half of the run.
RollRun roll(const PlantModel& model, double rate, double duration, double settle = 0.5) {
  PlantSimulator sim(model);
  const Vec3 p0 = sim.device(0).position;
  const Mat3 a = model.coils().fieldPerAmpMatrix(p0).inverse();
  const auto field = [&](double t, Vec3& b, Vec3& db) {
    b = kField * Vec3(std::sin(rate * t), 0.0, std::cos(rate * t));  // z -> x: about +y
    db = kField * rate * Vec3(std::cos(rate * t), 0.0, -std::sin(rate * t));
  };
  const Vec3 dipole = model.device(0).dynamics().dipole;
  double psi = 0.0, psi_prev = 0.0;
  std::vector<double> t_slip, psi_slip;
  double alpha_prev = 0.0, field_sum = 0.0, psi_half = 0.0, t_half = -1.0, x_half = 0.0;
  long n = 0;
  while (sim.time() < duration - 1e-9) {
    testing::stepWithField(sim, a, field);
    const DeviceSnapshot d = sim.device(0);
    const Vec3 m = d.orientation * dipole;
    const double raw = std::atan2(m.x(), m.z());
    psi += std::remainder(raw - psi_prev, 2.0 * kPi);
    psi_prev = raw;
    const double t = sim.time();
    const double alpha = rate * t - psi;
    if (t > settle && std::floor(alpha / (2.0 * kPi)) > std::floor(alpha_prev / (2.0 * kPi))) {
      const double level = 2.0 * kPi * std::floor(alpha / (2.0 * kPi));
      const double f = (level - alpha_prev) / (alpha - alpha_prev);  // the crossing, interpolated in the step
      const double dt = model.config().integration.step;
      t_slip.push_back(t - dt + f * dt);
      psi_slip.push_back(rate * t_slip.back() - level);
    }
    alpha_prev = alpha;
    if (t_half < 0.0 && t >= 0.5 * duration) {
      t_half = t;
      psi_half = psi;
      x_half = d.position.x();
    }
    field_sum += d.outputs.field.norm();
    ++n;
  }
  RollRun r;
  r.slips = static_cast<int>(t_slip.size()) - 1;
  r.mean_field = field_sum / static_cast<double>(n);
  r.travel = sim.device(0).position.x() - p0.x();
  r.travel_late = sim.device(0).position.x() - x_half;
  if (r.slips >= 3)
    r.mean_rate = (psi_slip.back() - psi_slip.front()) / (t_slip.back() - t_slip.front());
  else
    r.mean_rate = (psi - psi_half) / (sim.time() - t_half);
  return r;
}

// Eq 5 vs the plant, N42 device alone, the step-out from its own parameters and the field it felt.
TEST(RollingDevices, MeanRotationFollowsEq5WithTheBodysOwnStepOut) {
  const PlantModel model(singleDevice(0));
  const auto& cyl = dynamic_cast<const device::RollingCylinderModel&>(model.device(0));
  const double so_nominal = cyl.dipole.norm() * kField / cyl.rolling_drag;  // mu0 |m| |H| / c
  for (double x : {0.5, 0.7, 0.9, 1.1, 1.5, 2.0, 3.0}) {
    const double rate = x * so_nominal;
    const double slip_period = x > 1.0 ? 2.0 * kPi / (so_nominal * std::sqrt(x * x - 1.0)) : 0.0;
    const RollRun r = roll(model, rate, x > 1.0 ? 0.6 + 8.0 * slip_period : 1.5);
    const double so = cyl.dipole.norm() * r.mean_field / cyl.rolling_drag;
    const double expected = stepout::meanRotationRate(rate, so);
    EXPECT_NEAR(r.mean_rate / expected, 1.0, 0.01) << "x = " << x << ": plant " << r.mean_rate << " rad/s, eq 5 "
                                                   << expected << " rad/s, " << r.slips << " slips";
    if (x > 1.0) EXPECT_GE(r.slips, 5) << "x = " << x;
    EXPECT_NEAR(r.mean_field / kField, 1.0, 5e-3);  // the coils off centre, as the device rolls along
    EXPECT_GT(r.travel, 0.0);  // rolls along +x (with slip: the file's distance per revolution)
  }
}

// The step-out each device shows, from its mean rotation above step-out (eq 5 inverted: w_so^2 = 2 w_h m - m^2,
// as the seed fitted fig.4(a)), is the seed's: 2.75 Hz (N42) and 3.88 Hz (N52) at 8 mT.
TEST(RollingDevices, StepOutsAreTheSeeds) {
  const double seed_hz[2] = {2.75, 3.88};
  for (int k = 0; k < 2; ++k) {
    const PlantModel model(singleDevice(k));
    for (double rate_hz : {5.0, 7.0}) {
      const double rate = 2.0 * kPi * rate_hz;
      const RollRun r = roll(model, rate, 3.0);
      const double so = std::sqrt(2.0 * rate * r.mean_rate - r.mean_rate * r.mean_rate);
      EXPECT_NEAR(so / (2.0 * kPi) / seed_hz[k], 1.0, 0.01)
          << model.device(0).deviceId() << " at " << rate_hz << " Hz: step-out " << so / (2.0 * kPi) << " Hz";
    }
    // And the device locks just below it, slips just above (1 % either side).
    EXPECT_LT(roll(model, 0.99 * 2.0 * kPi * seed_hz[k], 4.0, 1.0).slips, 0) << model.device(0).deviceId();
    EXPECT_GE(roll(model, 1.01 * 2.0 * kPi * seed_hz[k], 4.0, 1.0).slips, 0) << model.device(0).deviceId();
  }
}

// Distance per revolution while synchronous: the file's (rolling with slip against the floor's friction).
TEST(RollingDevices, AdvancePerRevolutionIsTheFiles) {
  for (int k = 0; k < 2; ++k) {
    const PlantModel model(singleDevice(k));
    const double rate = 2.0 * kPi * 1.0;  // fig.5(a): 1 Hz, below both step-outs
    const RollRun r = roll(model, rate, 3.0);
    const double per_rev = r.travel_late / (rate * 1.5 / (2.0 * kPi));
    EXPECT_NEAR(per_rev / model.device(0).description().distance_per_revolution, 1.0, 0.01)
        << model.device(0).deviceId();
  }
}

}  // namespace
}  // namespace rotamag::plant
