// rotamag-magnet-scenario: flies the magnet bench's scenario (deploy/scenarios/ch4.yaml: seed ch.4 sec. III and
// ch.5 on the permanent-magnet rig) by sending one magnet task per segment to the field planner, records what the
// plant, planner and motor drive publish, and writes CSV files, the table (stdout, summary.md, summary.json) and
// the picture (bench.png) into --out. Rows whose device or plant is not the running one are skipped, with the
// reason in the table.
// Device poses: when the magnet rig's localization configuration exists and its poses arrive, the planner uses
// them; otherwise this job relays the plant's ground truth as the device pose, and the table says so.
// Exit: 0 done, 2 bad scenario or plant file, 3 peers not found, 4 no ground truth recorded, 5 a bound failed,
// 130 interrupted (outputs are still written).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "magnet_scenario_dds.h"
#include "rotamag/bench/magnet_figure.h"
#include "rotamag/bench/magnet_metrics.h"
#include "rotamag/bench/magnet_plant_info.h"
#include "rotamag/bench/magnet_report.h"
#include "rotamag/bench/magnet_scenario.h"

namespace fs = std::filesystem;
using namespace rotamag;
using namespace rotamag::bench;

namespace {

std::string envOr(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::string(v) : fallback;
}

// Sleeps `seconds` on the process clock (model time on the simulated clock); false if shutdown was requested.
bool wait(Clock& clk, double seconds) {
  const int64_t until = clk.nowNs() + secondsToNs(seconds);
  while (!clk.sleepUntil(until))
    if (rotamag::dds::shutdown::requested()) return false;
  return !rotamag::dds::shutdown::requested();
}

}  // namespace

int main(int argc, char** argv) {
  const std::string config_dir = envOr("ROTAMAG_CONFIG_DIR", std::string(ROTAMAG_BENCH_SOURCE_DIR) + "/deploy/config");
  CLI::App app{"rotamag magnet scenario: magnet tasks per segment -> recorded run, table and picture"};
  std::string scenario_path = std::string(ROTAMAG_BENCH_SOURCE_DIR) + "/deploy/scenarios/ch4.yaml";
  std::string out_dir = "bench-out";
  std::string plant_path = envOr("ROTAMAG_PLANT_CONFIG", config_dir + "/plant_magnet.yaml");
  std::string localization_path = config_dir + "/localization_magnet.yaml";
  app.add_option("--scenario", scenario_path, "scenario YAML file")->capture_default_str();
  app.add_option("--out", out_dir, "output folder")->capture_default_str();
  app.add_option("--plant", plant_path, "the running plant's configuration (holder spin axis, lumen, devices)")
      ->capture_default_str();
  app.add_option("--localization-config", localization_path,
                 "the magnet rig's localization configuration: if it exists, wait for its poses before relaying ground truth")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  MagnetScenario sc;
  MagnetPlantInfo plant;
  try {
    sc = loadMagnetScenario(scenario_path);
    plant = readMagnetPlantInfo(plant_path);
  } catch (const std::exception& e) {
    spdlog::error("magnet-scenario: {}", e.what());
    return 2;
  }
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  for (const char* f : {"summary.md", "summary.json", "bench.png"}) fs::remove(fs::path(out_dir) / f, ec);

  rotamag::dds::shutdown::install();
  std::unique_ptr<MagnetScenarioNode> dds_node;
  try {
    dds_node = std::make_unique<MagnetScenarioNode>(sc.device_id, plant.holder_spin_axis);
  } catch (const std::exception& e) {
    spdlog::error("magnet-scenario: cannot join the DDS domain: {}", e.what());
    return 1;
  }
  MagnetScenarioNode& node = *dds_node;
  spdlog::info("magnet scenario '{}': {} segments, {:.0f} s, device {}, plant {}", sc.name, sc.segments.size(), sc.duration(),
               sc.device_id, plant_path);
  const std::string missing = node.waitForPeers(std::chrono::milliseconds(static_cast<int64_t>(sc.match_timeout * 1000)));
  if (!missing.empty()) {
    spdlog::error("magnet-scenario: not matched within {:.0f} s:{}", sc.match_timeout, missing);
    return 3;
  }
  node.joinClock();  // lock-step (simulated clock): the plant waits for this loop
  Clock& clk = node.clock();

  // Device poses for the planner: the localization's, or the ground truth relayed.
  MagnetRunInfo info;
  info.scenario_file = scenario_path;
  info.plant_config = plant_path;
  if (fs::exists(localization_path)) {
    for (double waited = 0; waited < sc.pose_timeout && !node.foreignPoseSeen(); waited += 0.1)
      if (!wait(clk, 0.1)) break;
  }
  if (node.foreignPoseSeen()) {
    info.poses = "localized (rotamag-localization, " + localization_path + ")";
  } else {
    node.startRelay();
    info.poses = fs::exists(localization_path)
                     ? "ground truth relayed as the pose: " + localization_path + " exists but no pose came within " +
                           std::to_string(static_cast<int>(sc.pose_timeout)) + " s"
                     : "ground truth relayed as the pose (localization off: ROTAMAG_MAGNET_LOCALIZATION="
                       "localization_magnet.yaml runs it; the rig's cameras frame a 60 x 60 mm floor)";
  }
  spdlog::info("magnet-scenario: device poses: {}", info.poses);
  wait(clk, 1.0);  // ground truth of every device the plant runs, and the relay's first poses

  // Rows whose device or plant is not the running one are skipped; the timeline closes up over them.
  const std::set<std::string> devices = node.devicesSeen();
  std::vector<std::string> skipped(sc.segments.size());
  double t_acc = 0;
  for (std::size_t i = 0; i < sc.segments.size(); ++i) {
    MagnetSegment& s = sc.segments[i];
    const std::string need = s.requires_.device.empty() ? s.device_id : s.requires_.device;
    std::string seen;
    for (const auto& d : devices) seen += (seen.empty() ? "" : ", ") + d;
    if (!devices.count(need) || !devices.count(s.device_id)) {
      skipped[i] = "device " + need + " not in the running plant (its devices: " + (seen.empty() ? "none" : seen) + ")";
    } else if (!s.requires_.plant_key.empty() && !plant.keys.count(s.requires_.plant_key)) {
      skipped[i] = "the plant (" + fs::path(plant_path).filename().string() + ") has no '" + s.requires_.plant_key + "'";
    }
    if (!skipped[i].empty()) {
      spdlog::warn("magnet-scenario: segment '{}' skipped: {}", s.name, skipped[i]);
      s.duration = 0;
    }
    s.start = t_acc;
    t_acc += s.duration;
  }

  const int64_t start_ns = rotamag::dds::nowNs();
  node.startRecording(start_ns);
  const int64_t t0 = clk.nowNs();
  std::vector<Vec3> device_starts(sc.segments.size(), Vec3::Zero());
  bool interrupted = false;
  for (std::size_t i = 0; i < sc.segments.size() && !interrupted; ++i) {
    const MagnetSegment& s = sc.segments[i];
    if (!skipped[i].empty()) continue;
    while (!clk.sleepUntil(t0 + secondsToNs(s.start)))
      if (rotamag::dds::shutdown::requested()) break;
    if (rotamag::dds::shutdown::requested()) {
      interrupted = true;
      break;
    }
    const auto dev = node.latestDevice(s.device_id);
    device_starts[i] = dev.value_or(Vec3::Zero());
    const Vec3& d = device_starts[i];
    spdlog::info("[{:6.1f} s] segment {}/{} '{}' for {:.0f} s, device at ({:.1f}, {:.1f}, {:.1f}) mm", s.start, i + 1,
                 sc.segments.size(), s.name, s.duration, d.x() * 1e3, d.y() * 1e3, d.z() * 1e3);
    if (s.cancel) {
      node.sendCancel(s.device_id, static_cast<int>(i));
    } else {
      node.sendTask(s.task, s.device_id, d, static_cast<int>(i));
    }
  }
  if (!interrupted) {
    while (!clk.sleepUntil(t0 + secondsToNs(sc.duration())))
      if (rotamag::dds::shutdown::requested()) break;
    interrupted = rotamag::dds::shutdown::requested();
  }
  node.sendCancel(sc.device_id, static_cast<int>(sc.segments.size()) - 1);  // the drive retracts
  wait(clk, 0.3);  // the last samples in flight

  const MagnetRecording rec = node.snapshot();
  dds_node.reset();

  info.outcome = interrupted ? "interrupted" : rec.truth.empty() ? "no ground truth received" : "completed";
  info.counts = {{"ground_truth", rec.truth.size()}, {"magnet_state", rec.magnet.size()}, {"planner_status", rec.planner.size()},
                 {"drive_status", rec.drive.size()}, {"poses", rec.poses.size()}, {"tasks", rec.tasks.size()}};
  const auto rows = magnetRowMetrics(sc, rec, skipped, device_starts);
  try {
    info.files = writeMagnetCsv(rec, out_dir);
  } catch (const std::exception& e) {
    spdlog::error("magnet-scenario: {}", e.what());
  }
  const std::string png = (fs::path(out_dir) / "bench.png").string();
  if (writeMagnetFigure(png, sc, rec, rows, device_starts))
    info.picture = fs::absolute(png).string();
  else
    spdlog::error("magnet-scenario: cannot write {}", png);
  std::ofstream(fs::path(out_dir) / "summary.md") << formatMagnetSummaryMarkdown(sc, info, rows);
  std::ofstream(fs::path(out_dir) / "summary.json") << magnetSummaryJson(sc, info, rows).dump(2) << "\n";
  std::printf("\n%s\ndevice poses: %s\n", formatMagnetTable(rows).c_str(), info.poses.c_str());
  std::printf("samples: %zu ground truth, %zu magnet state, %zu planner status, %zu drive status, %zu poses\n", rec.truth.size(),
              rec.magnet.size(), rec.planner.size(), rec.drive.size(), rec.poses.size());
  std::printf("picture: %s\n", info.picture.empty() ? "(not written)" : info.picture.c_str());
  std::fflush(stdout);
  for (const auto& m : rows)
    if (m.pass && !*m.pass) spdlog::error("magnet-scenario: row '{}' failed: {}", m.name, m.failure);

  if (interrupted) return 130;
  if (rec.truth.empty()) return 4;
  return allMagnetRowsPassed(rows) ? 0 : 5;
}
