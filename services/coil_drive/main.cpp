// rotamag-coil-drive: rotating-field setpoints -> coil current commands at rate_hz (docs/drive.md).
//   rotamag-coil-drive [--config drive.yaml] [--coils coils.yaml] [--port sim|comedi] [--realtime]
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <chrono>
#include <memory>
#include <thread>
#include <string>
#include <vector>

#include "dds_adapter.h"
#include "rotamag/config/coil_config.h"
#include "rotamag/dds/node.h"
#include "rotamag/dds/operator_ack.h"
#include "rotamag/dds/sequence_guard.h"
#include "rotamag/dds/sim_clock.h"
#include "rotamag/drive/drive_config.h"
#include "rotamag/drive/drive_controller.h"
#include "rotamag/drive_core/loop_timing.h"
#ifdef ROTAMAG_HAVE_COMEDI
#include "rotamag/drive/comedi_coil_port.h"
#endif

namespace {

using namespace rotamag::drive;
namespace rdds = rotamag::dds;
namespace msg = rotamag::msg;
using rotamag::CoilConfig;
using rotamag::ConfigError;
using rotamag::FieldAllocator;
using rotamag::configPath;
using rotamag::loadCoilConfig;

constexpr int kFinalZeroRepeats = 25;        // the last word, 20 ms apart (500 ms)
constexpr double kShutdownGrace = 1.0;       // [s] hard stop of the loop after a shutdown request
constexpr double kRejectReportPeriod = 0.2;  // [s] at most this often a rejection goes to health as an error
constexpr double kStatsLogPeriod = 10.0;     // [s]
const std::string kMeasuredStateCounter = "measured_coil_state";

std::unique_ptr<CoilPort> makePort(const DriveConfig& cfg, const CoilConfig& coils,
                                   rdds::Writer<msg::CoilCommand>* command_writer, bool wall_clock) {
  // The sim port streams when a horizon is configured (the simulated amplifiers play the schedule).
  if (cfg.port == "sim")
    return std::make_unique<SimCoilPort>(*command_writer, cfg.stream_horizon > 0 ? cfg.safe_ramp_time : 0.0,
                                         wall_clock);
#ifdef ROTAMAG_HAVE_COMEDI
  if (cfg.port == "comedi") return std::make_unique<ComediCoilPort>(cfg.comedi, coils.channelLimits());
#else
  (void)coils;
  if (cfg.port == "comedi") throw std::runtime_error("this build has no comedi port (libcomedi was not found)");
#endif
  throw std::runtime_error("unknown port '" + cfg.port + "'");
}

int run(int argc, char** argv) {
  CLI::App app{"rotamag coil-current drive: rotating-field setpoints -> coil current commands"};
  std::string config_file = configPath("drive.yaml");
  std::string coils_file = configPath("coils.yaml");
  std::string port_override;
  bool realtime = false;
  app.add_option("--config", config_file, "drive configuration (YAML)")->capture_default_str();
  app.add_option("--coils", coils_file, "coil-system configuration (YAML)")->capture_default_str();
  app.add_option("--port", port_override, "hardware port, overrides the config")->check(CLI::IsMember({"sim", "comedi"}));
  app.add_flag("--realtime", realtime, "run the loop under SCHED_FIFO (warns if not permitted)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  DriveConfig cfg;
  CoilConfig coils;
  try {
    cfg = loadDriveConfig(config_file);
    if (!port_override.empty()) cfg.port = port_override;
    coils = loadCoilConfig(coils_file);
  } catch (const ConfigError& e) {
    spdlog::error("[coil_drive] configuration error: {}", e.what());
    return 2;
  }
  const FieldAllocator allocator = makeDriveAllocator(coils, cfg);

  rdds::shutdown::install();
  // --realtime on the wall clock: the participant's receive and event threads, made next, inherit SCHED_FIFO 50,
  // so a setpoint reaches the inbox without queueing behind the plant's or the renderer's work (the watchdog
  // allows 4 setpoint periods); the loop itself is raised to 80 below.
  const bool realtime_middleware = realtime && !rdds::simulatedClockFromEnvironment();
  if (realtime_middleware) {
    std::string why;
    if (!tryRealtime(50, why)) spdlog::warn("[coil_drive] --realtime: middleware threads: {}", why);
  }
  rdds::Node node("coil-drive");
  rdds::ServiceClock clock(node);  // model time when ROTAMAG_CLOCK=sim (the plant's lock-step), else the wall
  std::unique_ptr<rdds::Writer<msg::CoilCommand>> command_writer;
  if (cfg.port == "sim") command_writer = node.makeWriter<msg::CoilCommandPubSubType>(rdds::topic::kCoilCommand, "stream");
  auto status_writer = node.makeWriter<msg::DriveStatusPubSubType>(rdds::topic::kDriveStatus, "stream");

  std::unique_ptr<CoilPort> port;
  try {
    port = makePort(cfg, coils, command_writer.get(), !clock.simulated());
  } catch (const std::exception& e) {
    node.reportError(std::string("cannot open port: ") + e.what());
    node.setState(rdds::HealthState::kError);
    node.publishHealthNow();
    return 3;
  }
  DriveController drive(cfg, allocator, *port);
  auto* sim_port = dynamic_cast<SimCoilPort*>(port.get());  // carries setpoint provenance into commands
  // A port that reads its currents back (real hardware) publishes them as the amplifiers' state; a port that
  // does not (the sim port: the plant publishes its own) leaves rotamag/coil/state to others.
  std::unique_ptr<rdds::Writer<msg::CoilState>> state_writer;
  if (drive.measures()) {
    state_writer = node.makeWriter<msg::CoilStatePubSubType>(rdds::topic::kCoilState, "stream");
    spdlog::info("[coil_drive] port {} measures the coil currents: publishing {} at {} Hz", port->name(),
                 rdds::topic::kCoilState, cfg.state_rate_hz);
  }

  DriveInbox inbox;
  // Duplicates and replays change nothing (rotamag/dds/sequence_guard.h; counted stale_seq:<topic>).
  rdds::SequenceGuard setpoint_seq(node, rdds::topic::kFieldSetpoint), control_seq(node, rdds::topic::kDriveControl);
  auto setpoint_reader = node.makeReader<msg::RotatingFieldSetpointPubSubType>(
      rdds::topic::kFieldSetpoint, "setpoint",
      [&inbox, &setpoint_seq](const msg::RotatingFieldSetpoint& m, const eprosima::fastdds::dds::SampleInfo& info) {
        if (setpoint_seq.fresh(info, m.header().seq())) inbox.pushSetpoint(fromMsg(m));
      });
  rdds::OperatorAckWriter acks(node, msg::RESPONDER_DRIVE);  // answers stop / enable (issue 11)
  auto control_reader = node.makeReader<msg::DriveControlPubSubType>(
      rdds::topic::kDriveControl, "command",
      [&inbox, &node, &control_seq](const msg::DriveControl& m, const eprosima::fastdds::dds::SampleInfo& info) {
        if (!control_seq.fresh(info, m.header().seq())) return;
        if (node.dropIfWrittenBeforeStart(info, m.enable() ? "enable" : "stop")) return;
        inbox.pushControl(m.enable(), m.reason().to_string(), m.command_id());
      });

  if (realtime && clock.simulated()) {
    spdlog::info("[coil_drive] --realtime ignored on the simulated clock: the loop keeps model time exactly");
    realtime = false;
  }
  if (realtime) {
    std::string why;
    if (!tryRealtime(80, why)) {
      spdlog::warn("[coil_drive] --realtime: {}; running with normal scheduling", why);
    } else if (!why.empty()) {
      spdlog::warn("[coil_drive] --realtime: {}", why);
    } else {
      spdlog::info("[coil_drive] SCHED_FIFO priority 80, memory locked");
    }
  }

  if (drive.core().streaming())
    spdlog::info("[coil_drive] streamed output: {} s of samples per command, then {} s ramp to 0 A",
                 cfg.stream_horizon, cfg.safe_ramp_time);
  spdlog::info("[coil_drive] port {}, {} Hz, watchdog {} s, max {} T at {} rad/s, mode {}, {} clock", port->name(),
               cfg.rate_hz, cfg.watchdog_timeout, cfg.max_field, cfg.max_omega, modeName(drive.mode()),
               clock.simulated() ? "simulated (lock-step)" : "wall");
  node.setState(rdds::HealthState::kOk);

  clock.join();  // lock-step: from here the plant waits for every tick of this loop
  PeriodicLoop loop(cfg.rate_hz, &clock.get());
  const int status_every = std::max(1, static_cast<int>(std::lround(cfg.rate_hz / cfg.status_rate_hz)));
  const int state_every = std::max(1, static_cast<int>(std::lround(cfg.rate_hz / cfg.state_rate_hz)));
  msg::CoilState state_msg;
  std::vector<DriveInbox::Item> items;
  std::vector<DriveEvent> events;
  items.reserve(256);
  events.reserve(256);
  msg::DriveStatus status_msg;
  double last_reject_report = -1e9;
  uint64_t rejects_unreported = 0;
  double shutdown_at = 0;
  double last_stats_log = 0;
  uint64_t reported_overruns = 0;
  bool first = true;

  while (true) {
    const double now = loop.waitNext();
    if (first) {
      last_stats_log = now;
      first = false;
    }
    if (const uint64_t dropped = inbox.take(items)) node.count("inbox_dropped", dropped);
    for (const DriveInbox::Item& it : items) {
      if (it.is_control) {
        spdlog::info("[coil_drive] DriveControl enable={} reason='{}'", it.enable, it.reason);
        const ControlResult r = drive.applyControl(it.enable, it.reason, now);
        acks.answer(it.command_id, it.enable ? "enable" : "stop", r.accepted, r.reason);
        continue;
      }
      const SetpointResult r = drive.applySetpoint(it.setpoint, now);
      if (r.accepted && sim_port) sim_port->setSourceFrameStamp(it.setpoint.enable ? it.setpoint.source_frame_stamp_ns : 0);
      if (!r.accepted) {
        node.count("rejected_setpoints");
        // Every rejection is counted; the error report is rate-limited so a bad publisher cannot flood health.
        if (now - last_reject_report >= kRejectReportPeriod) {
          node.reportError("rejected setpoint from '" + it.setpoint.device_id + "': " + r.reason +
                           (rejects_unreported ? " (+" + std::to_string(rejects_unreported) + " more)" : ""));
          last_reject_report = now;
          rejects_unreported = 0;
        } else {
          ++rejects_unreported;
        }
      }
    }

    if (rdds::shutdown::requested() && !drive.shutdownRequested()) {
      spdlog::info("[coil_drive] shutdown requested: ramping to zero");
      node.setState(rdds::HealthState::kStopping);
      drive.requestShutdown();
      shutdown_at = now;
    }

    drive.tick(now);

    drive.takeEvents(events);
    for (const DriveEvent& e : events) {
      switch (e.kind) {
        case DriveEvent::Kind::kRejected:
          break;  // reported above
        case DriveEvent::Kind::kLimitChanged:
          spdlog::warn("[coil_drive] {}", e.message);
          node.count("limit_changes");
          break;
        case DriveEvent::Kind::kHardClamp:
          node.count("hard_clamps");
          node.reportError(e.message);
          break;
        case DriveEvent::Kind::kWatchdog:
          node.count("watchdog_trips");
          node.reportError(e.message);
          if (!drive.shutdownRequested()) node.setState(rdds::HealthState::kDegraded);
          break;
        case DriveEvent::Kind::kModeChanged:
          spdlog::info("[coil_drive] {}", e.message);
          if (drive.shutdownRequested()) break;
          if (drive.mode() == DriveMode::kRunning || drive.mode() == DriveMode::kIdle ||
              drive.mode() == DriveMode::kDisabled)
            node.setState(rdds::HealthState::kOk);
          break;
        case DriveEvent::Kind::kStreamExpired:
          // The drive was not scheduled for longer than the horizon: the amplifiers went to 0 A (they flag it on
          // rotamag/coil/state as it happens); reported here once the drive runs again.
          node.count("stream_expired");
          node.reportError(e.message);
          spdlog::warn("[coil_drive] {}", e.message);
          break;
        case DriveEvent::Kind::kMeasurement:
          node.count("measure_errors");
          node.reportError(e.message);
          break;
        case DriveEvent::Kind::kPortError:
        case DriveEvent::Kind::kFault:
          node.count("faults");
          node.reportError(e.message);
          node.setState(rdds::HealthState::kError);
          break;
      }
    }

    if (loop.ticks() % status_every == 0 || drive.shutdownComplete()) {
      toMsg(drive.status(), status_msg);
      status_writer->write(status_msg);
    }
    if (state_writer && loop.ticks() % state_every == 0 && drive.status().currents_measured) {
      toCoilState(drive.status(), allocator.fieldPerAmp(), state_msg);
      state_writer->write(state_msg);
      node.count(kMeasuredStateCounter);  // on health: this drive's coil/state is measured, not modelled
    }
    if (loop.overruns() != reported_overruns) {
      node.count("overruns", loop.overruns() - reported_overruns);
      reported_overruns = loop.overruns();
    }
    if (now - last_stats_log >= kStatsLogPeriod) {
      spdlog::info("[coil_drive] loop: {}", loop.summary());
      last_stats_log = now;
    }
    if (drive.shutdownComplete()) break;
    if (drive.shutdownRequested() && now - shutdown_at > kShutdownGrace) {
      spdlog::warn("[coil_drive] shutdown ramp did not complete within {} s; forcing zeros", kShutdownGrace);
      break;
    }
  }

  // Whatever happened above, the last word to the amplifiers is zero.
  // Repeated over 500 ms: a best-effort reader that is behind (the SHM transport hands it every sample in order;
  // streamed commands are kB) must still get it before this writer goes away. 5 repeats over 100 ms were all lost
  // 1 run in 5 on a loaded machine (MotorDriveProcess.FollowsSetpointsAndRetractsWhenTheStreamStops); 25 over
  // 500 ms: 10 of 10.
  try {
    for (int k = 0; k < kFinalZeroRepeats; ++k) {
      port->zero();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  } catch (const std::exception& e) {
    spdlog::error("[coil_drive] final zero failed: {}", e.what());
  }
  spdlog::info("[coil_drive] stopped; loop: {}; {} setpoints accepted, {} rejected", loop.summary(),
               drive.status().accepted_setpoints, drive.status().rejected_setpoints);
  node.publishHealthNow();
  // Readers go first (no callback into a dead inbox), then writers; the Node deletes the rest.
  setpoint_reader.reset();
  control_reader.reset();
  port.reset();
  command_writer.reset();
  state_writer.reset();
  status_writer.reset();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    spdlog::error("[coil_drive] fatal: {}", e.what());
    return 1;
  }
}
