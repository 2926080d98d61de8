// rotamag-plant-sim: the simulated physical world (amplifiers, Helmholtz coils, actuator magnet, devices) on DDS.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <cstdlib>
#include <exception>
#include <memory>
#include <string>

#include "camera_publisher.h"
#include "plant_cameras.h"
#include "plant_dds.h"
#include "rotamag/config/coil_config.h"
#include "rotamag/dds/node.h"
#include "rotamag/plant/plant_config.h"
#include "rotamag/plant/plant_report.h"

int main(int argc, char** argv) {
  CLI::App app{"rotamag plant simulator: amplifiers, Helmholtz coils, actuator magnet; helical swimmers and rolling "
               "spheres (seed ch.2, ch.4)"};
  std::string config_file = rotamag::configPath("plant.yaml");
  rotamag::plant::PlantRunOptions options;
  app.add_option("--config", config_file, "plant configuration file")->capture_default_str();
  app.add_option("--duration", options.duration, "model time to run [s], 0 = until SIGINT/SIGTERM")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_flag("--realtime,!--no-realtime", options.realtime,
               "pace model time to the wall clock (default) or run as fast as possible");
  bool sim_clock = false;
  std::string lockstep_wait, lockstep_hold = "coil-drive,motor-drive";
  app.add_flag("--sim-clock", sim_clock,
               "simulated clock: this plant is the lock-step clock master (same as ROTAMAG_CLOCK=sim)");
  app.add_option("--lockstep-wait", lockstep_wait,
                 "simulated clock: comma-separated services that must join before the first step "
                 "(default: ROTAMAG_LOCKSTEP_WAIT)");
  app.add_option("--lockstep-hold", lockstep_hold,
                 "simulated clock: services whose silence stalls the clock instead of being dropped")
      ->capture_default_str();
  app.add_option("--lockstep-quantum", options.lockstep_quantum,
                 "simulated clock: model time per tick [s] (a multiple of the integration step)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--lockstep-drop-after", options.lockstep_drop_after,
                 "simulated clock: wall seconds another participant may stay silent before it is dropped")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  bool cameras = true;
  app.add_flag("--cameras,!--no-cameras", cameras,
               "render and publish the camera rig named by the config's 'cameras:' key (default, if there is one)");
  CLI11_PARSE(app, argc, argv);
  if (sim_clock) setenv("ROTAMAG_CLOCK", "sim", 1);
  if (lockstep_wait.empty())
    if (const char* w = std::getenv("ROTAMAG_LOCKSTEP_WAIT")) lockstep_wait = w;
  auto split = [](const std::string& s) {
    std::vector<std::string> out;
    std::string cur;
    for (char c : s + ",") {
      if (c == ',') {
        if (!cur.empty()) out.push_back(cur);
        cur.clear();
      } else if (c != ' ') {
        cur += c;
      }
    }
    return out;
  };
  options.lockstep_wait = split(lockstep_wait);
  options.lockstep_hold = split(lockstep_hold);

  rotamag::dds::shutdown::install();
  try {
    const rotamag::plant::PlantModel model(rotamag::plant::loadPlantConfig(config_file));
    spdlog::info("plant: configuration {}", config_file);
    rotamag::plant::logPlantSummary(model);
    const rotamag::plant::PlantCameras rig = rotamag::plant::loadPlantCameras(model.config());
    if (!rig.enabled()) spdlog::info("plant: no cameras configured (plant.yaml key 'cameras')");
    if (rig.enabled() && !cameras) spdlog::info("plant: cameras of {} disabled by --no-cameras", rig.rig_file);
    rotamag::dds::Node node("plant-sim");
    std::unique_ptr<rotamag::plant::CameraPublisher> publisher;
    if (rig.enabled() && cameras)
      publisher = std::make_unique<rotamag::plant::CameraPublisher>(rig, model.config().integration.step, node);
    rotamag::plant::PlantDdsService service(model, node, publisher.get());
    return service.run(options);
  } catch (const rotamag::ConfigError& e) {
    spdlog::error("plant: configuration error: {}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("plant: {}", e.what());
    return 1;
  }
}
