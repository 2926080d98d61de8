#include "teleop_command.h"

#include <chrono>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <thread>

#include <spdlog/spdlog.h>

#include "rotamag/dds/msg_convert.h"
#include "rotamag/dds/node.h"
#include "rotamag/dds/sim_clock.h"
#include "rotamag/msg/devicePubSubTypes.h"
#include "teleop_config.h"
#include "teleop_controller.h"
#include "teleop_evdev.h"
#include "teleop_loop.h"
#include "teleop_replay.h"

namespace rotamag::teleop {

int runTeleop(const TeleopRun& run) {
  TeleopConfig config;
  try {
    config = loadTeleopConfig(run.config_path);
  } catch (const std::exception& e) {
    std::cerr << "rotamag teleop: " << e.what() << std::endl;
    return 2;
  }
  if (!run.input.empty()) config.input = run.input;

  dds::shutdown::install();
  dds::Node node("rotamag-teleop");
  dds::ServiceClock clock(node);  // a simulated bench: the replay runs on model time
  Clock& clk = clock.get();
  std::unique_ptr<InputEventSource> source;
  try {
    if (!run.replay.empty()) {
      source = std::make_unique<ReplaySource>(loadEventRecording(run.replay), clk, "replay " + run.replay);
    } else {
      source = std::make_unique<EvdevSource>(config.input, clk);
    }
  } catch (const std::exception& e) {
    std::cerr << "rotamag teleop: " << e.what() << std::endl;
    return 2;
  }
  std::unique_ptr<TeleopController> ctrl;
  try {
    ctrl = std::make_unique<TeleopController>(
        config, TeleopMapper(config, [&](uint16_t code) { return source->axisRange(code); }));
  } catch (const std::exception& e) {
    std::cerr << "rotamag teleop: " << e.what() << std::endl;
    return 2;
  }
  std::ofstream record;
  if (!run.record.empty()) {
    record.open(run.record);
    if (!record) {
      std::cerr << "rotamag teleop: cannot write " << run.record << std::endl;
      return 2;
    }
    record << "# rotamag teleop recording of " << source->name() << "\n";
    for (const auto& m : config.axes)
      if (m.mapped) writeAxisLine(record, m.code, source->axisRange(m.code));
  }

  auto writer = node.makeWriter<msg::VelocityCommandPubSubType>(dds::topic::kVelocityCommand, "command");
  if (!writer->waitForMatch(std::chrono::milliseconds(static_cast<int>(run.wait * 1000)))) {
    std::cerr << "rotamag teleop: no planner subscribed to " << dds::topic::kVelocityCommand << " within " << run.wait
              << " s (domain " << node.domain() << ")" << std::endl;
    return 3;
  }
  // A replay on a simulated bench takes part in the lock-step: the plant waits for it, so the recorded timing
  // holds exactly in model time (a device's events come in wall time: a rig runs on the wall clock).
  if (clock.simulated() && !run.replay.empty()) clock.join();
  msg::VelocityCommand cmd;
  cmd.device_id(config.device_id);
  cmd.timeout(config.command_timeout);
  cmd.command_id(0);  // a stream: no acknowledgement per command
  auto send = [&](const Vec3& v) {
    cmd.velocity(dds::toMsg(v));
    cmd.header().stamp_ns(0);
    writer->write(cmd);
  };
  spdlog::info("rotamag teleop: {} -> {} on {} ({} Hz, lease {} s, input timeout {} s, dead-man {})", source->name(),
               config.device_id, dds::topic::kVelocityCommand, config.rate_hz, config.command_timeout,
               config.input_timeout, config.deadman_name);

  const int64_t start = clk.nowNs();
  const int64_t end = run.duration > 0 ? start + secondsToNs(run.duration) : std::numeric_limits<int64_t>::max();
  TeleopLoopHooks hooks;
  hooks.send = [&](const Vec3& v, int64_t) { send(v); };
  hooks.stop_requested = [] { return dds::shutdown::requested(); };
  if (record) hooks.on_event = [&](const InputEvent& e, int64_t now) {
    writeEventLine(record, {(now - start) * 1e-9, e.type, e.code, e.value});
  };
  hooks.on_state = [](bool streaming, TeleopController::Stop why) {
    static const char* kWhy[] = {"", "dead-man released", "no input events for input_timeout", "shutdown"};
    if (streaming) {
      spdlog::info("rotamag teleop: dead-man held: streaming velocity commands");
    } else {
      spdlog::info("rotamag teleop: {}: zero velocity sent; the planner stops when its lease runs out",
                   kWhy[static_cast<int>(why)]);
    }
  };
  const TeleopEnd how = runTeleopLoop(*source, *ctrl, clk, end, hooks);
  int rc = 0;
  if (how == TeleopEnd::kInputGone) {
    std::cerr << "rotamag teleop: " << source->name() << " went away (zero velocity sent)" << std::endl;
    rc = 6;
  }
  if (clock.sim()) clock.sim()->leave();  // the plant no longer waits for this process
  // The last (zero) command reaches every matched planner before the participant goes: acknowledged, or 2 s.
  if (!writer->waitForAcknowledgments(std::chrono::milliseconds(2000)))
    spdlog::warn("rotamag teleop: not every reader acknowledged the last velocity command within 2 s");
  spdlog::info("rotamag teleop: {} velocity commands sent", ctrl->published());
  return rc;
}

}  // namespace rotamag::teleop
