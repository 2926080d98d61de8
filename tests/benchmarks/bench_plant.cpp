// Real-time factor of the plant model (services/plant_sim/lib), unpaced, realtime_factor = model seconds per wall
// second:
//  - coil rig: 10 s of model time, the shipped plant.yaml (one seed swimmer, axis vertical), a 5 mT field rotating
//    about z at 20 rad/s commanded every 1 ms with its current rates (as the coil-current drive does); with the
//    default closed-form circuit step, and (…FullStateCvode) with CVODE on the full state at every step (the path
//    before issue 12);
//  - magnet rig: 10 s of model time, the shipped plant_magnet.yaml (ch.4's rolling sphere on the floor under the
//    rotating actuator magnet, point-dipole field), the magnet held at its configured pose and spun about x at
//    1.5 rad/s (below ch.4 eq 20's 1.96 rad/s there), commanded every 1 ms as the motor drive does.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "rotamag/config/coil_config.h"
#include "rotamag/plant/plant_config.h"
#include "rotamag/plant/plant_model.h"
#include "rotamag/plant/plant_simulator.h"

namespace {

using namespace rotamag;
using namespace rotamag::plant;

const PlantModel& shippedModel() {
  static const PlantModel model(loadPlantConfig(configPath("plant.yaml")));
  return model;
}

void plantRealTimeFactor(benchmark::State& state, CircuitIntegration circuit) {
  const PlantModel& model = shippedModel();
  const Mat3 amp_per_tesla = model.coils().fieldPerAmpMatrix(Vec3::Zero()).inverse();
  const double b0 = 5e-3, omega = 20.0, model_time = 10.0;
  const int steps = static_cast<int>(std::lround(model_time / model.config().integration.step));
  SimulatorStats last;
  double z_travel = 0.0;
  for (auto _ : state) {
    PlantSimulator sim(model, circuit);
    const double z0 = sim.device(0).position.z();
    for (int k = 0; k < steps; ++k) {
      const double t = sim.time();
      const Vec3 b(b0 * std::cos(omega * t), b0 * std::sin(omega * t), 0.0);
      const Vec3 db(-b0 * omega * std::sin(omega * t), b0 * omega * std::cos(omega * t), 0.0);
      sim.setCommand(amp_per_tesla * b, amp_per_tesla * db, true);
      sim.step();
      benchmark::DoNotOptimize(sim.device(0));
    }
    z_travel = sim.device(0).position.z() - z0;
    last = sim.stats();
  }
  state.counters["realtime_factor"] =
      benchmark::Counter(model_time * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["cvode_steps"] = static_cast<double>(last.cvode_steps);
  state.counters["rhs_evals"] = static_cast<double>(last.rhs_evaluations);
  state.counters["reinits"] = static_cast<double>(last.reinits);
  state.counters["renormalisations"] = static_cast<double>(last.renormalisations);
  state.counters["z_travel_mm"] = z_travel * 1e3;
  state.counters["closed_form_steps"] = static_cast<double>(last.closed_form_steps);
  state.counters["switches"] = static_cast<double>(last.integrator_switches);
}
void BM_PlantRealTimeFactor(benchmark::State& state) { plantRealTimeFactor(state, CircuitIntegration::kClosedForm); }
BENCHMARK(BM_PlantRealTimeFactor)->Unit(benchmark::kMillisecond)->Iterations(3);
void BM_PlantRealTimeFactorFullStateCvode(benchmark::State& state) {
  plantRealTimeFactor(state, CircuitIntegration::kCvode);
}
BENCHMARK(BM_PlantRealTimeFactorFullStateCvode)->Unit(benchmark::kMillisecond)->Iterations(3);

const PlantModel& magnetModel() {
  static const PlantModel model(loadPlantConfig(configPath("plant_magnet.yaml")));
  return model;
}

void BM_MagnetPlantRealTimeFactor(benchmark::State& state) {
  const PlantModel& model = magnetModel();
  const double omega = 1.5, model_time = 10.0;
  const int steps = static_cast<int>(std::lround(model_time / model.config().integration.step));
  SimulatorStats last;
  double travel = 0.0;
  for (auto _ : state) {
    PlantSimulator sim(model);
    if (!sim.hasCommandedMagnet()) {
      state.SkipWithError("plant_magnet.yaml has no commanded rotating_dipole");
      return;
    }
    const MagnetSnapshot start = sim.magnet();
    const Vec3 p0 = sim.device(0).position;
    for (int k = 0; k < steps; ++k) {
      const double t = sim.time();
      sim.setMagnetCommand(start.state.position, start.state.orientation, omega * t, omega, true);
      sim.step();
      benchmark::DoNotOptimize(sim.device(0));
    }
    travel = (sim.device(0).position - p0).head<2>().norm();
    last = sim.stats();
  }
  state.counters["realtime_factor"] =
      benchmark::Counter(model_time * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["cvode_steps"] = static_cast<double>(last.cvode_steps);
  state.counters["rhs_evals"] = static_cast<double>(last.rhs_evaluations);
  state.counters["reinits"] = static_cast<double>(last.reinits);
  state.counters["roll_mm"] = travel * 1e3;
}
BENCHMARK(BM_MagnetPlantRealTimeFactor)->Unit(benchmark::kMillisecond)->Iterations(3);

// One right-hand-side evaluation (three channels, exact loop field and gradient, 6x6 mobility).
void BM_PlantDerivative(benchmark::State& state) {
  const PlantModel& model = shippedModel();
  PlantWorkspace ws = model.makeWorkspace();
  std::vector<double> y(model.stateSize()), ydot(model.stateSize());
  model.initialState(y.data());
  y[0] = 2.0;
  y[1] = -1.0;
  PlantInputs in;
  for (auto _ : state) {
    model.derivative(0.0, y.data(), in, ws, ydot.data());
    benchmark::DoNotOptimize(ydot.data());
  }
}
BENCHMARK(BM_PlantDerivative);

}  // namespace

BENCHMARK_MAIN();
