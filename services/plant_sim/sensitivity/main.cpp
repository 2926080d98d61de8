// rotamag-sensitivity: seed ch.2 sec.4.4 — the fig.7a command (0.1 mm/s, 30 deg above horizontal) flown open loop
// with the planner's viscosity 15 % over / under the truth. Prints a markdown table: the seed's figures, the
// algebra (eq 54 both ways), and the plant simulator (measured swimmer, no DDS) without and with buoyancy.
// docs/physics.md, "Sensitivity to the planner's viscosity (ch. 2 sec. 4.4)".
#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>
#include <vector>

#include "sensitivity_sec44.h"

using namespace rotamag;
using namespace rotamag::sensitivity;

namespace {

std::string cell(const Achieved& a) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%+.1f %% / %+.1f %% (%.2f°, %.4f mm/s)", a.elevationChangePct(), a.speedChangePct(),
                a.elevation_deg, a.speed * 1e3);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"seed ch.2 sec.4.4: open-loop velocity error from a wrong planner viscosity (markdown table)"};
  std::string device = configPath("devices/swimmer_measured.yaml");
  double field = kFieldMagnitude;
  double settle = 4.0;
  int window = 4;
  app.add_option("--device", device, "device file of the true swimmer (default devices/swimmer_measured.yaml)");
  app.add_option("--field", field, "rotating-field magnitude [T]");
  app.add_option("--settle", settle, "field periods of transient before measuring");
  app.add_option("--window", window, "field periods measured (whole periods)");
  CLI11_PARSE(app, argc, argv);

  try {
    const plant::DeviceSpec spec = plant::loadDeviceSpec(device);
    const plant::PlantConfig dry = plantWith(spec, false);  // seed: f = m g = 8.7e-5 N, no buoyancy
    const plant::PlantConfig wet = plantWith(spec, true);   // plant.yaml's fluid density: net weight
    const HelicalMobility seed = seedMobility();
    const PlannerNumbers wet_numbers = plannerNumbers(wet, field);
    const PlannerNumbers dry_numbers = plannerNumbers(dry, field);
    // The planner's mobility at the right viscosity: sec.4.3's shortcut of the device's measured entries (the seed's
    // numbers for swimmer_measured.yaml), or the device's eq 40-41 numbers for an RFT device.
    const double eta_scale = dry.fluid.viscosity / spec.measured.viscosity;
    const HelicalMobility base =
        spec.resistance_model == plant::ResistanceModel::kMeasured
            ? HelicalMobility::fromResistance(spec.measured.a11 * eta_scale, spec.measured.a22 * eta_scale,
                                              spec.measured.b11 * eta_scale)
            : dry_numbers.mobility;

    std::printf("Seed ch.2 sec.4.4, fig.7a command: %.2f mm/s at %+.0f° elevation. Seed and algebra: sec.4.3 d11 = %.4f, "
                "d22 = %.5f m/(N s), e11 = %.4e m, W = %.2e N. Planner in the plant runs: d11 = %.4f, d22 = %.5f, "
                "e11 = %.4e; d11 and d22 divided by eta_planner/eta_true.\n",
                kCommandSpeed * 1e3, kCommandElevationDeg, seed.d11, seed.d22, seed.e11, kSeedWeight, base.d11,
                base.d22, base.e11);
    std::printf("Plant: %s (resistance_model %s), %.1f mT, settle %.1f periods, mean over %d periods.\n",
                device.c_str(), spec.resistance_model == plant::ResistanceModel::kMeasured ? "measured" : "rft",
                field * 1e3, settle, window);
    std::printf("Plant device's own eq 40-41 numbers: d11 = %.4f, d22 = %.5f, e11 = %.4e; weight %.4e N (no "
                "buoyancy), %.4e N (with).\n\n",
                dry_numbers.mobility.d11, dry_numbers.mobility.d22, dry_numbers.mobility.e11, dry_numbers.weight,
                wet_numbers.weight);

    struct Row {
      const char* label;
      double ratio;
      double seed_el, seed_sp;
      bool has_seed;
    };
    const std::vector<Row> rows = {
        {"+15 % (overpredicted)", kSeedOver.viscosity_ratio, kSeedOver.elevation_pct, kSeedOver.speed_pct, true},
        {"0 (right)", 1.0, 0, 0, false},
        {"−15 % (underpredicted)", kSeedUnder.viscosity_ratio, kSeedUnder.elevation_pct, kSeedUnder.speed_pct, true},
    };
    std::printf("Elevation change in %% of the commanded 30° (the seed's convention), speed change in %%; "
                "(achieved elevation, speed).\n\n");
    std::printf("| planner's viscosity | seed | algebra (eq 54) | plant, no buoyancy (W = 8.7e-5 N) | plant with "
                "buoyancy (W = %.3g N), planner told W | plant with buoyancy, planner W = 8.7e-5 N |\n",
                wet_numbers.weight);
    std::printf("|---|---|---|---|---|---|\n");
    std::string notes;
    for (const Row& r : rows) {
      const Achieved alg = algebraic(seed, kSeedWeight, r.ratio);
      const HelicalMobility planner = plannerMobility(base, r.ratio);
      auto fly = [&](const plant::PlantConfig& cfg, double planner_weight) {
        const HelicalVelocitySolution s =
            solveHelicalVelocity(commandVelocity(), gravityDirection(), planner_weight, planner);
        const OpenLoopRun run = runOpenLoop(cfg, s.axis, s.omega, field, settle, window);
        char buf[256];
        std::snprintf(buf, sizeof buf, "* %s, %s, planner W = %.3g N: x~ %.2f° above horizontal, Omega = %.4f rad/s; "
                      "dipole spin %.4f rad/s; angle x_h to x~ max %.2f°, mean %.2f°\n",
                      r.label, cfg.fluid.density > 0 ? "with buoyancy" : "no buoyancy", planner_weight,
                      std::asin(s.axis.z()) * 180 / kPi, s.omega, run.spin_rate, run.max_axis_error * 180 / kPi,
                      run.mean_axis_error * 180 / kPi);
        notes += buf;
        return run.achieved();
      };
      const Achieved dry_run = fly(dry, kSeedWeight);
      const Achieved wet_told = fly(wet, wet_numbers.weight);
      const Achieved wet_seed = fly(wet, kSeedWeight);
      char seed_cell[64];
      if (r.has_seed)
        std::snprintf(seed_cell, sizeof seed_cell, "%+.0f %% / %+.0f %%", r.seed_el, r.seed_sp);
      else
        std::snprintf(seed_cell, sizeof seed_cell, "—");
      std::printf("| %s | %s | %s | %s | %s | %s |\n", r.label, seed_cell, cell(alg).c_str(), cell(dry_run).c_str(),
                  cell(wet_told).c_str(), cell(wet_seed).c_str());
    }
    std::printf("\nPlant runs (open loop, %.1f mT):\n\n%s", field * 1e3, notes.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rotamag-sensitivity: %s\n", e.what());
    return 2;
  }
  return 0;
}
