// rotamag-motor-drive: magnet setpoints -> magnet commands at rate_hz (docs/drive.md "Motor drive").
//   rotamag-motor-drive [--config motor_drive.yaml] [--realtime]
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <chrono>
#include <memory>
#include <thread>
#include <string>
#include <vector>

#include <rotamag/msg/coilPubSubTypes.h>  // DriveControl

#include "dds_adapter.h"
#include "rotamag/config/coil_config.h"  // configPath, ConfigError
#include "rotamag/dds/sequence_guard.h"
#include "rotamag/dds/node.h"
#include "rotamag/dds/operator_ack.h"
#include "rotamag/dds/sim_clock.h"
#include "rotamag/drive_core/loop_timing.h"
#include "rotamag/motor_drive/canopen_motor_port.h"
#include "rotamag/motor_drive/motor_config.h"
#include "rotamag/motor_drive/motor_drive.h"
#include "rotamag/motor_drive/robot_arm.h"
#include "rotamag/motor_drive/socketcan_transport.h"

namespace {

using namespace rotamag::motor;
namespace rdds = rotamag::dds;
namespace msg = rotamag::msg;
using rotamag::ConfigError;
using rotamag::configPath;
using rotamag::drive::PeriodicLoop;
using rotamag::drive::modeName;
using rotamag::drive::tryRealtime;

constexpr int kFinalZeroRepeats = 25;        // the last word, 20 ms apart (500 ms)
constexpr double kShutdownGrace = 1.0;       // [s] beyond shutdown_ramp_time: hard stop of the loop
constexpr double kRejectReportPeriod = 0.2;  // [s] at most this often a rejection goes to health as an error
constexpr double kStatsLogPeriod = 10.0;     // [s]

int run(int argc, char** argv) {
  CLI::App app{"rotamag actuator-motor drive: magnet setpoints -> magnet pose and spin commands"};
  std::string config_file = configPath("motor_drive.yaml");
  bool realtime = false;
  app.add_option("--config", config_file, "motor drive configuration (YAML)")->capture_default_str();
  app.add_flag("--realtime", realtime, "run the loop under SCHED_FIFO (warns if not permitted)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  MotorDriveConfig cfg;
  try {
    cfg = loadMotorDriveConfig(config_file);
  } catch (const ConfigError& e) {
    spdlog::error("[motor_drive] configuration error: {}", e.what());
    return 2;
  }

  rdds::shutdown::install();
  // --realtime on the wall clock: the participant's threads inherit SCHED_FIFO 50 (see the coil drive).
  if (realtime && !rdds::simulatedClockFromEnvironment()) {
    std::string why;
    if (!tryRealtime(50, why)) spdlog::warn("[motor_drive] --realtime: middleware threads: {}", why);
  }
  rdds::Node node("motor-drive");
  rdds::ServiceClock clock(node);  // model time when ROTAMAG_CLOCK=sim (the plant's lock-step), else the wall
  auto command_writer = node.makeWriter<msg::MagnetCommandPubSubType>(rdds::topic::kMagnetCommand, "stream");
  auto status_writer = node.makeWriter<msg::MagnetDriveStatusPubSubType>(rdds::topic::kMagnetDriveStatus, "stream");
  // The port factory (motor_port.h): sim = commands to the plant; canopen = a CiA 402 spin axis on SocketCAN and
  // the arm (docs/drive.md "canopen port"). The drive logic below never asks which one it has.
  std::unique_ptr<CanTransport> can;
  std::unique_ptr<RobotArm> arm;
  std::unique_ptr<MotorPort> port;
  if (cfg.port == "canopen") {
    if (clock.simulated()) {
      spdlog::error("[motor_drive] port canopen drives hardware: it runs on the wall clock, not ROTAMAG_CLOCK=sim");
      return 2;
    }
    try {
      can = std::make_unique<SocketCanTransport>(cfg.can_interface);
    } catch (const std::exception& e) {
      spdlog::error("[motor_drive] port canopen: {}", e.what());
      return 2;
    }
    arm = std::make_unique<FixedMount>();  // cfg.arm == "none" (validated)
    port = std::make_unique<CanopenMotorPort>(cfg.canopen, *can, *arm, cfg.retract_position,
                                              [&clock] { return clock.get().now(); });
  } else {
    // Streams when a horizon is configured: the plant's arm and motor play the schedule through a stall.
    port = std::make_unique<SimMotorPort>(*command_writer, cfg.retract_position,
                                          cfg.stream_horizon > 0 ? cfg.max_speed : 0.0, !clock.simulated());
  }
  MotorDrive drive(cfg, *port);

  MotorInbox inbox;
  // Duplicates and replays change nothing (rotamag/dds/sequence_guard.h; counted stale_seq:<topic>).
  rdds::SequenceGuard setpoint_seq(node, rdds::topic::kMagnetSetpoint), control_seq(node, rdds::topic::kDriveControl);
  auto setpoint_reader = node.makeReader<msg::MagnetSetpointPubSubType>(
      rdds::topic::kMagnetSetpoint, "setpoint",
      [&inbox, &setpoint_seq](const msg::MagnetSetpoint& m, const eprosima::fastdds::dds::SampleInfo& info) {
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
    spdlog::info("[motor_drive] --realtime ignored on the simulated clock: the loop keeps model time exactly");
    realtime = false;
  }
  if (realtime) {
    std::string why;
    if (!tryRealtime(80, why)) {
      spdlog::warn("[motor_drive] --realtime: {}; running with normal scheduling", why);
    } else if (!why.empty()) {
      spdlog::warn("[motor_drive] --realtime: {}", why);
    } else {
      spdlog::info("[motor_drive] SCHED_FIFO priority 80, memory locked");
    }
  }

  spdlog::info("[motor_drive] port {}, {} Hz, watchdog {} s, spin <= {} rad/s, pose <= {} m/s, retract [{}, {}, {}], "
               "mode {}, {} clock",
               port->name(), cfg.rate_hz, cfg.watchdog_timeout, cfg.max_spin_rate, cfg.max_speed,
               cfg.retract_position.x(), cfg.retract_position.y(), cfg.retract_position.z(), modeName(drive.mode()),
               clock.simulated() ? "simulated (lock-step)" : "wall");
  node.setState(rdds::HealthState::kOk);

  clock.join();  // lock-step: from here the plant waits for every tick of this loop
  PeriodicLoop loop(cfg.rate_hz, &clock.get());
  const int status_every = std::max(1, static_cast<int>(std::lround(cfg.rate_hz / cfg.status_rate_hz)));
  std::vector<MotorInbox::Item> items;
  std::vector<DriveEvent> events;
  items.reserve(256);
  events.reserve(256);
  msg::MagnetDriveStatus status_msg;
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
    for (const MotorInbox::Item& it : items) {
      if (it.is_control) {
        spdlog::info("[motor_drive] DriveControl enable={} reason='{}'", it.enable, it.reason);
        const ControlResult r = drive.applyControl(it.enable, it.reason, now);
        acks.answer(it.command_id, it.enable ? "enable" : "stop", r.accepted, r.reason);
        continue;
      }
      const SetpointResult r = drive.applySetpoint(it.setpoint, now);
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
      spdlog::info("[motor_drive] shutdown requested: stopping the spin and retracting");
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
          spdlog::warn("[motor_drive] {}", e.message);
          node.count("limit_changes");
          break;
        case DriveEvent::Kind::kHardClamp:
          node.count("hard_clamps");
          node.reportError(e.message);
          break;
        case DriveEvent::Kind::kWatchdog:
          node.count("watchdog_trips");
          node.reportError(e.message + " (retracting)");
          if (!drive.shutdownRequested()) node.setState(rdds::HealthState::kDegraded);
          break;
        case DriveEvent::Kind::kModeChanged:
          spdlog::info("[motor_drive] {}", e.message);
          if (drive.shutdownRequested()) break;
          if (drive.mode() == DriveMode::kRunning || drive.mode() == DriveMode::kIdle ||
              drive.mode() == DriveMode::kDisabled)
            node.setState(rdds::HealthState::kOk);
          break;
        case DriveEvent::Kind::kStreamExpired:
          // Stalled beyond the horizon: the magnet went on spinning towards the retract point; reported on resume.
          node.count("stream_expired");
          node.reportError(e.message);
          spdlog::warn("[motor_drive] {}", e.message);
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
    if (loop.overruns() != reported_overruns) {
      node.count("overruns", loop.overruns() - reported_overruns);
      reported_overruns = loop.overruns();
    }
    if (now - last_stats_log >= kStatsLogPeriod) {
      spdlog::info("[motor_drive] loop: {}", loop.summary());
      last_stats_log = now;
    }
    if (drive.shutdownComplete()) break;
    if (drive.shutdownRequested() && now - shutdown_at > cfg.shutdown_ramp_time + kShutdownGrace) {
      spdlog::warn("[motor_drive] retract did not complete within {} s; commanding the safe state",
                   cfg.shutdown_ramp_time + kShutdownGrace);
      break;
    }
  }

  // Whatever happened above, the last word to the motor is the safe state (retract point, no spin).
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
    spdlog::error("[motor_drive] final zero failed: {}", e.what());
  }
  spdlog::info("[motor_drive] stopped; loop: {}; {} setpoints accepted, {} rejected", loop.summary(),
               drive.status().accepted_setpoints, drive.status().rejected_setpoints);
  node.publishHealthNow();
  // Readers go first (no callback into a dead inbox), then writers; the Node deletes the rest.
  setpoint_reader.reset();
  control_reader.reset();
  port.reset();
  arm.reset();
  can.reset();
  command_writer.reset();
  status_writer.reset();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    spdlog::error("[motor_drive] fatal: {}", e.what());
    return 1;
  }
}
