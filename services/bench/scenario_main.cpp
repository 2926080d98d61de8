// rotamag-scenario: flies a bench scenario (deploy/scenarios/ch2.yaml: the seed's ch.2 figs 6-8 manoeuvres)
// by publishing velocity commands (open loop) and position goals (closed loop, on localized poses), records
// what the plant, localization, planner and drive publish, and writes CSV files,
// the summary table (stdout, summary.md, summary.json) and the picture (bench.png) into --out.
// --replot redraws the table and picture from the CSV files of an earlier run, without DDS.
// Exit: 0 done, 2 bad scenario (or unreadable CSV), 3 peers not found, 4 no ground truth recorded, 5 an expectation failed,
// 130 interrupted (outputs are still written).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <thread>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "rotamag/bench/bench_figure.h"
#include "rotamag/bench/metrics.h"
#include "rotamag/bench/report.h"
#include "rotamag/bench/scenario.h"
#include "scenario_dds.h"

namespace fs = std::filesystem;
using namespace rotamag;
using namespace rotamag::bench;

namespace {

// summary.md, summary.json, bench.png (and the CSV files unless they are the input); prints the table.
void writeOutputs(const Scenario& sc, RunInfo& info, const Recording& rec, const std::string& out_dir, bool write_csv) {
  info.counts = {{"commands", rec.commands.size()}, {"goals", rec.goals.size()}, {"poses", rec.poses.size()},
                 {"ground_truth", rec.ground_truth.size()}, {"planner_status", rec.planner.size()},
                 {"coil_state", rec.coil.size()}, {"drive_status", rec.drive.size()}};
  const auto metrics = segmentMetrics(sc, rec);
  info.localization = localizationError(rec.poses, rec.ground_truth);
  if (write_csv) {
    try {
      info.files = writeCsv(rec, out_dir);
    } catch (const std::exception& e) {
      spdlog::error("scenario: {}", e.what());
    }
  }
  const std::string png = (fs::path(out_dir) / "bench.png").string();
  if (writeBenchFigure(png, sc, rec, metrics)) {
    info.picture = fs::absolute(png).string();
  } else {
    spdlog::error("scenario: cannot write {}", png);
  }
  std::ofstream(fs::path(out_dir) / "summary.md") << formatSummaryMarkdown(sc, info, metrics);
  std::ofstream(fs::path(out_dir) / "summary.json") << summaryJson(sc, info, metrics).dump(2) << "\n";

  std::printf("\n%s\n", formatTable(metrics).c_str());
  std::printf("%s\nclosed loop: %s\n", formatLocalization(info.localization).c_str(), info.closed_loop.c_str());
  std::printf("samples: %zu ground truth, %zu poses, %zu planner status, %zu coil state, %zu drive status, %zu commands, %zu goals\n",
              rec.ground_truth.size(), rec.poses.size(), rec.planner.size(), rec.coil.size(), rec.drive.size(),
              rec.commands.size(), rec.goals.size());
  std::printf("picture: %s\n", info.picture.empty() ? "(not written)" : info.picture.c_str());
  std::fflush(stdout);
  // With a plant the planner does not know (--viscosity-scale), open-loop bounds are expected to fail: that is
  // the model error being shown; they are reported but do not fail the run. Closed-loop bounds still count.
  const bool mismatched = info.viscosity_scale != 1.0;
  info.all_passed = true;
  for (const auto& m : metrics) {
    if (!m.pass || *m.pass) continue;
    if (mismatched && m.mode == "open") {
      spdlog::warn("scenario: open-loop segment '{}' outside its bounds with viscosity x {} (expected, not counted): {}", m.name,
                   info.viscosity_scale, m.failure);
      continue;
    }
    spdlog::error("scenario: segment '{}' failed: {}", m.name, m.failure);
    info.all_passed = false;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rotamag scenario runner: velocity-command segments -> recorded run, table and picture"};
  std::string scenario_path = std::string(ROTAMAG_BENCH_SOURCE_DIR) + "/deploy/scenarios/ch2.yaml";
  std::string out_dir = "bench-out";
  double scale = 0;
  bool replot = false;
  app.add_option("--scenario", scenario_path, "scenario YAML file")->capture_default_str();
  app.add_option("--out", out_dir, "output folder")->capture_default_str();
  app.add_option("--duration-scale", scale, "scale of every duration (default: ROTAMAG_SCENARIO_SCALE or 1)");
  app.add_flag("--replot", replot, "no DDS: read the CSV files in --out and write the table and picture again");
  CLI11_PARSE(app, argc, argv);

  if (scale <= 0) {
    const char* env = std::getenv("ROTAMAG_SCENARIO_SCALE");
    scale = env && *env ? std::atof(env) : 1.0;
  }
  // Set by rotamag-bench --viscosity-scale (the plant's fluid differs from the planner's model); for the report.
  const char* visc_env = std::getenv("ROTAMAG_VISCOSITY_SCALE");
  const double viscosity_scale = visc_env && *visc_env ? std::atof(visc_env) : 1.0;
  Scenario sc;
  try {
    sc = loadScenario(scenario_path, scale);
  } catch (const std::exception& e) {
    spdlog::error("scenario: {}", e.what());
    return 2;
  }
  std::error_code ec;
  if (replot) {
    RunInfo info;
    info.scenario_file = scenario_path;
    info.outcome = "replotted from CSV";
    info.viscosity_scale = viscosity_scale;
    try {
      const Recording rec = readCsv(out_dir);
      if (sc.hasClosedLoop()) info.closed_loop = rec.goals.empty() ? "skipped (no goal in goals.csv)" : "flown";
      writeOutputs(sc, info, rec, out_dir, false);
    } catch (const std::exception& e) {
      spdlog::error("scenario: {}", e.what());
      return 2;
    }
    return info.all_passed ? 0 : 5;
  }
  fs::create_directories(out_dir, ec);
  for (const char* f : {"summary.md", "summary.json", "bench.png"}) fs::remove(fs::path(out_dir) / f, ec);

  rotamag::dds::shutdown::install();
  std::unique_ptr<ScenarioNode> dds_node;
  try {
    dds_node = std::make_unique<ScenarioNode>(sc.device_id);
  } catch (const std::exception& e) {
    spdlog::error("scenario: cannot join the DDS domain: {}", e.what());
    return 1;
  }
  ScenarioNode& node = *dds_node;

  spdlog::info("scenario '{}': {} segments, {:.1f} s (scale {}), device {}; waiting up to {:.0f} s for planner and plant",
               sc.name, sc.segments.size(), sc.duration(), sc.duration_scale, sc.device_id, sc.match_timeout);
  const std::string missing = node.waitForPeers(std::chrono::milliseconds(static_cast<int64_t>(sc.match_timeout * 1000)));
  if (!missing.empty()) {
    spdlog::error("scenario: not matched within {:.0f} s:{}", sc.match_timeout, missing);
    node.node().reportError("peers missing:" + missing);
    return 3;
  }
  if (sc.enable_drive && !node.enableDrive(std::chrono::seconds(3))) {
    spdlog::warn("scenario: no reader of rotamag/drive/control; assuming the drive is enabled");
  }

  // Fixed-rate loop on the process clock (wall, or model time on the simulated clock); stamps likewise. Open-loop segments
  // send their velocity every tick. A closed-loop segment sends one goal, relative to the latest localized
  // position, as soon as that position is fresh (hovering until then); without a pose for pose_timeout the
  // closed loop is skipped and the run ends after the last open-loop segment.
  constexpr double kFreshPose = 0.3;      // [s] the planner rejects goals on poses older than its timeout (0.5 s)
  constexpr double kConfirmAfter = 1.0;   // [s] after a goal, the planner should report position mode
  node.joinClock();  // lock-step (simulated clock): the plant waits for every tick of this loop
  rotamag::Clock& clk = node.clock();
  const int64_t start_ns = rotamag::dds::nowNs();
  node.startRecording(start_ns);
  const int64_t t0 = clk.nowNs();
  const double period = 1.0 / sc.rate_hz;
  int last_segment = -1;
  bool interrupted = false;
  bool closed_disabled = false;   // no pose at all: every closed-loop segment is skipped
  bool goal_sent = false, goal_confirmed = false, goal_resent = false, segment_skipped = false;
  double goal_time = 0;
  double waiting_since = -1;      // [s] since when a closed-loop segment waits for a fresh pose (-1: not waiting)
  std::vector<std::string> skipped;
  std::string closed_reason;
  // The device's localized position at the scenario start (its first fresh pose): what recentre segments
  // return to, so that the open loop's drift is not carried from one figure into the next.
  std::optional<Vec3> origin;
  std::optional<Vec3> recentre_target;  // of the recentre being flown: checked when it ends
  auto goalFor = [&](const Segment& s, const Vec3& start, int seg) {
    std::vector<Vec3> wps;
    std::vector<double> speeds;
    if (s.recentre) {
      const Vec3 base = origin.value_or(start);
      Vec3 from = start;
      for (const auto& p : s.path) {
        // No descent cap: the planner reverses the spin through Omega = 0 instead of turning the axis over.
        const Vec3 to = base + p.offset;
        wps.push_back(to), speeds.push_back(p.speed);
        from = to;
      }
      recentre_target = wps.back();
      node.sendGoal(start, wps, speeds, sc.goal_tolerance, seg);
      return;
    }
    if (s.hold) {
      wps.push_back(start);
      speeds.push_back(0.0);  // a single waypoint at the start: hold it
    }
    for (const auto& p : s.path) wps.push_back(start + p.offset), speeds.push_back(p.speed);
    node.sendGoal(start, wps, speeds, sc.goal_tolerance, seg);
  };
  for (int64_t k = 0;; ++k) {
    const double t = k * period;
    if (t > (closed_disabled ? sc.openLoopEnd() : sc.duration())) break;
    if (rotamag::dds::shutdown::requested()) {
      interrupted = true;
      break;
    }
    while (!clk.sleepUntil(t0 + rotamag::secondsToNs(t)) && !rotamag::dds::shutdown::requested()) {
    }
    const int seg = sc.segmentAt(t);
    const Segment& s = sc.segments[static_cast<size_t>(seg)];
    if (!origin) {
      const auto p = node.latestPose();
      if (p && p->second <= kFreshPose) {
        origin = p->first;
        spdlog::info("[{:6.1f} s] start position (localized): ({:.3f}, {:.3f}, {:.3f}) mm", t, origin->x() * 1e3,
                     origin->y() * 1e3, origin->z() * 1e3);
      }
    }
    if (seg != last_segment) {
      if (recentre_target) {
        // The next segment starts from here: a re-centre that has not arrived and settled hands on its
        // motion (a hold then brakes past its start, a path starts off its line), so say so.
        const auto p = node.latestPose();
        if (p && p->second <= kFreshPose) {
          const double miss = (p->first - *recentre_target).norm();
          const auto& prev = sc.segments[static_cast<size_t>(last_segment)];
          if (miss > 0.1e-3) {
            spdlog::warn("scenario: '{}' ended {:.0f} um from its target (not settled; lengthen its duration)", prev.name, miss * 1e6);
          } else {
            spdlog::info("scenario: '{}' ended {:.0f} um from its target", prev.name, miss * 1e6);
          }
        }
        recentre_target.reset();
      }
      if (s.closed) {
        spdlog::info("[{:6.1f} s] segment {}/{} '{}' (closed loop): {} for {:.1f} s", t, seg + 1, sc.segments.size(), s.name,
                     s.hold ? std::string("hold the position") :
                     s.recentre ? fmt::format("back to the start position + ({:.1f}, {:.1f}, {:.1f}) mm at {:.3f} mm/s",
                                              s.path[0].offset.x() * 1e3, s.path[0].offset.y() * 1e3,
                                              s.path[0].offset.z() * 1e3, s.pathSpeed() * 1e3) :
                              fmt::format("{} waypoints at {:.3f} mm/s", s.path.size(), s.pathSpeed() * 1e3), s.duration);
      } else {
        spdlog::info("[{:6.1f} s] segment {}/{} '{}': {:.3f} mm/s for {:.1f} s", t, seg + 1, sc.segments.size(), s.name,
                     s.velocity.norm() * 1e3, s.duration);
      }
      last_segment = seg;
      goal_sent = goal_confirmed = goal_resent = segment_skipped = false;
    }
    if (!s.closed) {
      node.sendVelocity(sc.velocityAt(t), seg);
      waiting_since = -1;
      continue;
    }
    if (closed_disabled || segment_skipped) {
      node.sendVelocity(Vec3::Zero(), seg);  // hover through a skipped closed-loop segment
      continue;
    }
    const auto pose = node.latestPose();
    if (!goal_sent) {
      if (pose && pose->second <= kFreshPose && node.goalMatched()) {
        goalFor(s, pose->first, seg);
        goal_sent = true;
        goal_time = t;
        waiting_since = -1;
        if (t - s.start > 0.5) spdlog::warn("scenario: goal of '{}' sent {:.1f} s late (waited for a fresh pose)", s.name, t - s.start);
        continue;
      }
      node.sendVelocity(Vec3::Zero(), seg);  // hover while waiting for a pose
      if (waiting_since < 0) waiting_since = t;
      const bool timed_out = t - waiting_since >= sc.pose_timeout;
      if (timed_out && (!pose || !node.goalMatched())) {
        closed_reason = !node.goalMatched()
                            ? "the field planner does not read rotamag/device/goal"
                            : fmt::format("no pose of {} on rotamag/device/pose within {:.0f} s (is rotamag-localization running, and "
                                          "does plant.yaml have a `cameras:` key so that the plant renders camera frames?)",
                                          sc.device_id, sc.pose_timeout);
        closed_disabled = true;
        skipped.push_back(s.name);
        spdlog::error("scenario: closed loop SKIPPED: {}; the run ends after the open-loop part", closed_reason);
      } else if (timed_out || t + period >= s.end()) {
        // Poses came before but none is fresh: this segment is lost; the wait goes on into the next one
        // unless it already lasted pose_timeout.
        segment_skipped = true;
        skipped.push_back(s.name);
        if (timed_out) waiting_since = -1;
        spdlog::error("scenario: closed-loop segment '{}' SKIPPED: {}", s.name,
                      pose ? fmt::format("the latest pose of {} is {:.1f} s old (localization lost the device?)", sc.device_id, pose->second)
                           : fmt::format("no pose of {} yet", sc.device_id));
      }
      continue;
    }
    // Make sure the planner took it (a velocity command in flight would have overridden it): resend once.
    if (!goal_confirmed && t - goal_time >= kConfirmAfter) {
      goal_confirmed = true;
      if (node.plannerMode() != 2 && !goal_resent && pose && pose->second <= kFreshPose) {
        spdlog::warn("scenario: planner not in position mode 1 s after the goal of '{}' (mode {}); sending it again", s.name,
                     node.plannerMode());
        goalFor(s, pose->first, seg);
        goal_resent = true;
      }
    }
  }
  // The last samples in flight.
  rotamag::dds::shutdown::waitFor(std::chrono::milliseconds(300));

  const Recording rec = node.snapshot();
  dds_node.reset();  // leave the domain before the (slower) report

  RunInfo info;
  info.scenario_file = scenario_path;
  info.outcome = interrupted ? "interrupted" : rec.ground_truth.empty() ? "no ground truth received" : "completed";
  info.viscosity_scale = viscosity_scale;
  if (sc.hasClosedLoop()) {
    if (closed_disabled) {
      info.closed_loop = "SKIPPED: " + closed_reason;
    } else if (!skipped.empty()) {
      info.closed_loop = "flown, but skipped:";
      for (const auto& n : skipped) info.closed_loop += " '" + n + "'";
      info.closed_loop += " (no fresh pose)";
    } else {
      info.closed_loop = "flown";
    }
  }
  writeOutputs(sc, info, rec, out_dir, true);

  if (interrupted) return 130;
  if (rec.ground_truth.empty()) {
    spdlog::error("scenario: no ground truth from device {} was recorded", sc.device_id);
    return 4;
  }
  return info.all_passed ? 0 : 5;
}
