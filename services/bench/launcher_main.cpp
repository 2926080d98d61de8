// rotamag-bench: starts a whole topology from a compose file (deploy/bench.compose.yaml, also a valid Docker
// Compose file: docs/deploy.md) on a fresh DDS domain, each service its own process with prefixed output, runs
// the job to its end, stops everything in reverse order by PID and cleans the shared memory left behind.
// Exit code = the job's exit code.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include <CLI/CLI.hpp>

#include "health_probe.h"
#include "rotamag/bench/child_process.h"
#include "rotamag/bench/compose.h"
#include "rotamag/bench/device_override.h"
#include "rotamag/bench/domain.h"
#include "rotamag/bench/log_output.h"
#include "rotamag/bench/plant_override.h"
#include "rotamag/bench/signals.h"
#include "rotamag/bench/supervisor.h"

namespace fs = std::filesystem;
using namespace rotamag::bench;

namespace {

std::string envOr(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::string(v) : fallback;
}

std::string selfDirectory() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::current_path().string() : exe.parent_path().string();
}

}  // namespace

int main(int argc, char** argv) {
  const std::string source = envOr("ROTAMAG_SOURCE", ROTAMAG_BENCH_SOURCE_DIR);
  CLI::App app{"rotamag bench: run a simulated rig from a compose file (services + a job), then stop it cleanly"};
  std::string compose_path;  // default: the rig's
  std::string rig = "coil";
  std::string out_dir = "bench-out";
  int domain = -1;
  double scale = 1.0;
  double viscosity_scale = 1.0;
  bool check_only = false, no_colour = false, sim_clock = false;
  std::string device_file;
  std::string scenario_file;  // default: the rig's
  app.add_option("--compose", compose_path, "compose file (default: deploy/bench.compose.yaml, with --rig magnet deploy/bench_magnet.compose.yaml)");
  app.add_option("--rig", rig,
                 "coil: the Helmholtz bench (ch.2); magnet: the permanent-magnet bench (ch.4-5), plant_magnet.yaml, "
                 "its compose file and lock-step list")
      ->check(CLI::IsMember({"coil", "magnet"}))
      ->capture_default_str();
  app.add_option("--out", out_dir, "output folder (ROTAMAG_OUT)")->capture_default_str();
  app.add_option("--domain", domain, "DDS domain id (default: a free-looking one in 100..129 from the PID, below the tests' domains)")->check(CLI::Range(0, 232));
  app.add_option("--duration-scale", scale, "scale of every scenario duration (ROTAMAG_SCENARIO_SCALE), e.g. 0.2 for tests")
      ->check(CLI::PositiveNumber);
  app.add_option("--viscosity-scale", viscosity_scale,
                 "plant fluid viscosity x this, unknown to the planner: a copy of plant.yaml in --out (ROTAMAG_PLANT_CONFIG)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--device", device_file,
                 "fly this device file (e.g. deploy/config/devices/swimmer_measured.yaml) instead of plant.yaml's: a "
                 "copy of the configuration in --out/config, the planner calibrated on it by `rotamag calibrate model`")
      ->check(CLI::ExistingFile);
  app.add_option("--scenario", scenario_file,
                 "scenario the job flies (compose variable ROTAMAG_SCENARIO; default deploy/scenarios/ch2.yaml, with "
                 "--rig magnet ch4.yaml; deploy/bench.sh flies ch2_first_look.yaml unless --full)")
      ->check(CLI::ExistingFile);
  app.add_flag("--sim-clock", sim_clock,
               "simulated clock: every service follows the plant's model time in lock-step, as fast as the machine "
               "allows, with the same physics as paced (ROTAMAG_CLOCK=sim; docs/decisions.md)");
  app.add_flag("--check", check_only, "validate the compose file, print the start order and exit");
  app.add_flag("--no-colour", no_colour, "no ANSI colours in the prefixed output");
  CLI11_PARSE(app, argc, argv);
  const bool magnet_rig = rig == "magnet";
  if (compose_path.empty()) compose_path = source + (magnet_rig ? "/deploy/bench_magnet.compose.yaml" : "/deploy/bench.compose.yaml");
  if (magnet_rig && !device_file.empty()) {
    std::fprintf(stderr, "rotamag-bench: --device is for the coil rig (the magnet rig's device is in plant_magnet.yaml)\n");
    return 2;
  }

  PrefixedOutput output(stdout, !no_colour && ::isatty(STDOUT_FILENO));
  auto note = [&](const std::string& text) { output.line("bench", false, text); };

  std::error_code ec;
  const std::string out_abs = fs::absolute(out_dir).lexically_normal().string();
  if (domain < 0) domain = pickDomainId(static_cast<int>(::getpid()));

  std::map<std::string, std::string> vars = {
      {"ROTAMAG_BIN", envOr("ROTAMAG_BIN", selfDirectory())},
      {"ROTAMAG_SOURCE", source},
      {"ROTAMAG_CONFIG", envOr("ROTAMAG_CONFIG_DIR", source + "/deploy/config")},
      {"ROTAMAG_OUT", out_abs},
      {"ROTAMAG_DOMAIN_ID", std::to_string(domain)},
      // The job's scenario file (an argument of the job's command in the compose file, not an environment variable).
      {"ROTAMAG_SCENARIO", scenario_file.empty()
                               ? source + (magnet_rig ? "/deploy/scenarios/ch4.yaml" : "/deploy/scenarios/ch2.yaml")
                               : fs::absolute(scenario_file).lexically_normal().string()},
  };
  // --device: the configuration becomes a copy in which the plant flies that device, and the planner's
  // calibration is recomputed from it (calibrate model, as a lab would for a new device).
  std::string axis_calibration;  // --device: the planner calibration to complete with the axis response
  if (!device_file.empty() && !check_only) {
    try {
      fs::create_directories(out_abs);
      const DeviceOverride d = writeDeviceOverride(vars["ROTAMAG_CONFIG"], device_file, out_abs + "/config");
      std::ostringstream field;
      field << d.field_magnitude;
      ChildProcess cal({"calibrate", {vars["ROTAMAG_BIN"] + "/rotamag", "calibrate", "model", "--plant", d.plant_config,
                                      "--field", field.str(), "--out", d.calibration}, {}},
                       output);
      const std::optional<int> st = cal.wait(std::chrono::milliseconds(60000));
      if (!st || !WIFEXITED(*st) || WEXITSTATUS(*st) != 0) {
        std::fprintf(stderr, "rotamag-bench: --device: `rotamag calibrate model` failed\n");
        return 2;
      }
      vars["ROTAMAG_CONFIG"] = d.config_dir;
      axis_calibration = d.calibration;
      note("device " + device_file + " flown as '" + d.device_id + "'; configuration copy " + d.config_dir +
           ", planner calibrated on it: " + d.calibration);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "rotamag-bench: --device: %s\n", e.what());
      return 2;
    }
  }
  // The plant's configuration: plant.yaml, or with --viscosity-scale a modified copy in the output folder.
  const std::string plant_source =
      envOr("ROTAMAG_PLANT_CONFIG", vars["ROTAMAG_CONFIG"] + (magnet_rig ? "/plant_magnet.yaml" : "/plant.yaml"));
  vars["ROTAMAG_PLANT_CONFIG"] = viscosity_scale == 1.0 ? plant_source : out_abs + "/plant.yaml";
  auto text = [](double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  };
  // Everything the launcher exports to its services is a compose variable too: the compose file's
  // `environment:` (which the services need under Docker Compose, docs/deploy.md) then expands natively to the
  // launcher's own values instead of the container defaults.
  vars["ROTAMAG_SCENARIO_SCALE"] = text(scale);
  vars["ROTAMAG_VISCOSITY_SCALE"] = text(viscosity_scale);
  vars["ROTAMAG_CLOCK"] = sim_clock ? "sim" : envOr("ROTAMAG_CLOCK", "wall");
  vars["ROTAMAG_LOCKSTEP_WAIT"] = envOr(
      "ROTAMAG_LOCKSTEP_WAIT", magnet_rig ? "motor-drive,field-planner,scenario" : "coil-drive,field-planner,scenario");

  ComposeFile compose;
  try {
    compose = loadCompose(compose_path, vars);
  } catch (const ComposeError& e) {
    std::fprintf(stderr, "rotamag-bench: %s\n", e.what());
    return 2;
  }
  // A magnet-rig compose file flown as the coil rig would give its plant plant.yaml (the coils): say so.
  if (!magnet_rig && compose.find("motor-drive") && !compose.find("coil-drive")) {
    std::fprintf(stderr, "rotamag-bench: %s runs the motor drive (the magnet rig): add --rig magnet\n", compose_path.c_str());
    return 2;
  }
  const std::vector<std::string> order = startOrder(compose);
  size_t width = 9;  // "shm-clean"
  for (const auto& s : compose.services) width = std::max(width, s.name.size());
  output.setNameWidth(width);

  if (check_only) {
    std::printf("%s: %zu services, start order:", compose_path.c_str(), compose.services.size());
    for (const auto& n : order) std::printf(" %s%s", n.c_str(), compose.find(n)->job ? " (job)" : "");
    std::printf("\n");
    for (const auto& n : order) {
      std::printf("  %s:", n.c_str());
      for (const auto& a : compose.find(n)->command) std::printf(" %s", a.c_str());
      std::printf("\n");
    }
    return 0;
  }
  if (fs::create_directories(out_abs, ec); ec) {
    std::fprintf(stderr, "rotamag-bench: cannot create %s: %s\n", out_abs.c_str(), ec.message().c_str());
    return 2;
  }
  if (viscosity_scale != 1.0) {
    try {
      writeScaledPlantConfig(plant_source, vars["ROTAMAG_PLANT_CONFIG"], viscosity_scale);
    } catch (const PlantOverrideError& e) {
      std::fprintf(stderr, "rotamag-bench: --viscosity-scale: %s\n", e.what());
      return 2;
    }
    note("plant viscosity x " + text(viscosity_scale) + " (the planner keeps the nominal model): " + vars["ROTAMAG_PLANT_CONFIG"]);
  }

  // --device, second calibration step (issue 8): the plant as flown and the drive alone, on the simulated clock,
  // and `rotamag calibrate axis-response` against them; the planner derives its gains from the result.
  if (!axis_calibration.empty()) {
    const std::map<std::string, std::string> env = {{"ROTAMAG_DOMAIN_ID", std::to_string(domain)},
                                                    {"ROTAMAG_CLOCK", "sim"},
                                                    {"ROTAMAG_LOCKSTEP_WAIT", "coil-drive,rotamag-calibrate"}};
    const std::string bin = vars["ROTAMAG_BIN"], cfg = vars["ROTAMAG_CONFIG"];
    int code = 1;
    try {
      ChildProcess plant({"cal-plant", {bin + "/rotamag-plant-sim", "--config", vars["ROTAMAG_PLANT_CONFIG"]}, env}, output);
      ChildProcess drive({"cal-drive", {bin + "/rotamag-coil-drive", "--config", cfg + "/drive.yaml", "--coils",
                                        cfg + "/coils.yaml"}, env}, output);
      ChildProcess cli({"calibrate", {bin + "/rotamag", "calibrate", "axis-response", "--calibration", axis_calibration},
                        env}, output);
      const std::optional<int> st = cli.wait(std::chrono::minutes(10));
      code = st && WIFEXITED(*st) ? WEXITSTATUS(*st) : 1;
      cli.stop(std::chrono::seconds(5));
      drive.stop(std::chrono::seconds(5));
      plant.stop(std::chrono::seconds(5));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "rotamag-bench: --device: axis response: %s\n", e.what());
      return 2;
    }
    if (code != 0) {
      std::fprintf(stderr, "rotamag-bench: --device: `rotamag calibrate axis-response` failed\n");
      return 2;
    }
    note("axis response measured into " + axis_calibration + " (the planner's gains come from it)");
  }

  // Every child (and our own health reader) joins the fresh domain.
  SupervisorOptions options;
  options.environment = {
      {"ROTAMAG_DOMAIN_ID", std::to_string(domain)},
      {"ROTAMAG_OUT", out_abs},
      {"ROTAMAG_CONFIG_DIR", vars["ROTAMAG_CONFIG"]},
      {"ROTAMAG_SOURCE", source},
      {"ROTAMAG_SCENARIO_SCALE", vars["ROTAMAG_SCENARIO_SCALE"]},
      {"ROTAMAG_VISCOSITY_SCALE", vars["ROTAMAG_VISCOSITY_SCALE"]},
      {"ROTAMAG_PLANT_CONFIG", vars["ROTAMAG_PLANT_CONFIG"]},
  };
  if (sim_clock) {
    // The plant steps only once these have joined (the optional localization joins before the planner starts).
    options.environment["ROTAMAG_CLOCK"] = "sim";
    options.environment["ROTAMAG_LOCKSTEP_WAIT"] = vars["ROTAMAG_LOCKSTEP_WAIT"];
    note("simulated clock: lock-step on the plant's model time (waiting for " +
         options.environment["ROTAMAG_LOCKSTEP_WAIT"] + ")");
  }
  ::setenv("ROTAMAG_DOMAIN_ID", std::to_string(domain).c_str(), 1);
  signals::install();
  options.stop_signal = [] { return signals::received(); };
  options.note = note;

  std::unique_ptr<HealthProbe> probe;
  bool need_health = false;
  for (const auto& s : compose.services) need_health = need_health || s.ready.topic_health;
  if (need_health) {
    try {
      probe = std::make_unique<HealthProbe>();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "rotamag-bench: cannot join DDS domain %d to watch rotamag/health: %s\n", domain, e.what());
      return 1;
    }
    options.probe = probe.get();
  }

  std::ostringstream start;
  start << "domain " << domain << ", output " << out_abs << ", start order:";
  for (const auto& n : order) start << " " << n;
  note(start.str());

  const auto started = fs::file_time_type::clock::now();
  RunResult result;
  {
    Supervisor supervisor(compose, output, options);
    result = supervisor.run();
  }
  probe.reset();  // our participant goes before the shared-memory clean-up

  // Segments of processes that did not exit cleanly stay in /dev/shm; this removes only stale ones.
  ChildSpec clean{"shm-clean", {"fastdds", "shm", "clean"}, {}};
  if (!runToCompletion(clean, output, std::chrono::seconds(20))) note("'fastdds shm clean' not available (package fastdds-tools)");

  if (result.exit_code == 0) {
    note("done: " + result.reason);
  } else {
    note("FAILED (exit code " + std::to_string(result.exit_code) + "): " + result.reason);
  }
  // Only what this run wrote (the folder may hold an older run's files).
  for (const char* f : {"/summary.md", "/bench.png"}) {
    const fs::path p = out_abs + f;
    if (fs::exists(p, ec) && fs::last_write_time(p, ec) >= started) note(std::string(f + 1) + ": " + p.string());
  }
  return result.exit_code;
}
