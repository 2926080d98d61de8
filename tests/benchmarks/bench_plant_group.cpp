// Real-time factor of the plant with several devices (issue 10), unpaced: realtime_factor = model seconds per wall
// second. The rolling devices of seed ch.3 (plant_rolling_pair.yaml's N42 and N52 files, alternating) on the
// dish's floor, 15 mm apart on a grid (1, 2 or 8 devices; at 10 mm coaxial neighbours pull up to ~0.4 mN, twice
// a device's weight, and lift it off the floor, where the support/free switching makes CVODE crawl: docs/plant.md), in 8 mT rotating about +y at 7 Hz (above both
// step-outs, seed fig.5(b)), commanded every 1 ms with the current rates; 2 s of model time per iteration.
// Argument 1: magnetic interaction and device-device contact on (1) or off (0). Figures: docs/performance.md.
#include <benchmark/benchmark.h>

#include <cmath>

#include "rotamag/config/coil_config.h"
#include "rotamag/plant/plant_config.h"
#include "rotamag/plant/plant_model.h"
#include "rotamag/plant/plant_simulator.h"

namespace {

using namespace rotamag;
using namespace rotamag::plant;

PlantConfig group(int n, bool interaction) {
  PlantConfig cfg = loadPlantConfig(configPath("plant_rolling_pair.yaml"));
  const DevicePlacement n42 = cfg.devices[0], n52 = cfg.devices[1];
  cfg.devices.clear();
  for (int k = 0; k < n; ++k) {
    DevicePlacement d = (k % 2 == 0) ? n42 : n52;
    d.spec.device_id += "_" + std::to_string(k);
    d.initial_position.x() = -0.0225 + 0.015 * (k / 2);
    d.initial_position.y() = (k % 2 == 0) ? -0.0075 : 0.0075;
    cfg.devices.push_back(d);
  }
  cfg.interaction.magnetic = interaction;
  cfg.interaction.contact = interaction;
  return cfg;
}

void BM_PlantGroupRealTimeFactor(benchmark::State& state) {
  const PlantModel model(group(static_cast<int>(state.range(0)), state.range(1) != 0));
  const Mat3 amp_per_tesla = model.coils().fieldPerAmpMatrix(Vec3::Zero()).inverse();
  const double b0 = 8e-3, omega = 2.0 * kPi * 7.0, model_time = 2.0;
  const int steps = static_cast<int>(std::lround(model_time / model.config().integration.step));
  SimulatorStats last;
  for (auto _ : state) {
    PlantSimulator sim(model);
    for (int k = 0; k < steps; ++k) {
      const double t = sim.time();
      const Vec3 b(b0 * std::sin(omega * t), 0.0, b0 * std::cos(omega * t));
      const Vec3 db(b0 * omega * std::cos(omega * t), 0.0, -b0 * omega * std::sin(omega * t));
      sim.setCommand(amp_per_tesla * b, amp_per_tesla * db, true);
      sim.step();
      benchmark::DoNotOptimize(sim.device(0));
    }
    last = sim.stats();
    if (last.integrator_failures != 0) state.SkipWithError("integrator failures");
  }
  state.counters["realtime_factor"] =
      benchmark::Counter(model_time * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["cvode_steps"] = static_cast<double>(last.cvode_steps);
  state.counters["rhs_evals"] = static_cast<double>(last.rhs_evaluations);
  state.counters["reinits"] = static_cast<double>(last.reinits);
  state.counters["closed_form_steps"] = static_cast<double>(last.closed_form_steps);
}
BENCHMARK(BM_PlantGroupRealTimeFactor)
    ->ArgsProduct({{1, 2, 8}, {0, 1}})
    ->ArgNames({"devices", "interaction"})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
