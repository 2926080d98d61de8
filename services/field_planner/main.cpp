// rotamag-field-planner: operator velocity commands -> seed ch.2 algorithm -> rotating-field setpoints.
// DDS adapter around rotamag_planner (which holds the logic and is tested without DDS).
#include <chrono>
#include <ctime>
#include <condition_variable>
#include <vector>
#include <mutex>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "rotamag/config/coil_config.h"
#include "rotamag/dds/msg_convert.h"
#include "rotamag/dds/node.h"
#include "rotamag/dds/operator_ack.h"
#include "rotamag/dds/sequence_guard.h"
#include "rotamag/dds/sim_clock.h"
#include "rotamag/msg/coilPubSubTypes.h"
#include "rotamag/msg/devicePubSubTypes.h"
#include "rotamag/planner/field_planner.h"
#include "rotamag/planner/magnet_planner_config.h"
#include "rotamag/planner/planner_config.h"
#include "rotamag/planner/planner_seniority.h"
#include "rotamag/util/realtime.h"
#include "magnet_adapter.h"

namespace rotamag {
namespace {

using dds::toMsg;
using dds::fromMsg;

// The DDS side of the planner's outputs: setpoints, status and health.
// The planner library's modes are the IDL's PlannerMode (idl/device.idl), value for value.
static_assert(static_cast<int>(PlannerMode::kIdle) == msg::PLANNER_IDLE &&
                  static_cast<int>(PlannerMode::kVelocity) == msg::PLANNER_VELOCITY &&
                  static_cast<int>(PlannerMode::kPosition) == msg::PLANNER_POSITION &&
                  static_cast<int>(PlannerMode::kStopped) == msg::PLANNER_STOPPED,
              "PlannerMode (planner library) and msg::PlannerMode (idl/device.idl) differ");

class NodeSink : public PlannerSink {
 public:
  NodeSink(dds::Node& node, dds::Writer<msg::RotatingFieldSetpoint>& setpoints,
           dds::Writer<msg::PlannerStatus>& status)
      : node_(node), setpoints_(setpoints), status_(status) {}

  void setpoint(const PlannerSetpoint& p) override {
    msg::RotatingFieldSetpoint sp;
    sp.device_id(*p.device_id);
    sp.axis(toMsg(p.axis));
    sp.angular_velocity(p.omega);
    sp.magnitude(p.magnitude);
    sp.phase_reference(toMsg(Vec3::Zero()));
    sp.enable(p.enable);
    sp.source_frame_stamp_ns(p.source_frame_stamp_ns);
    setpoints_.write(sp);
  }
  void status(const PlannerStatusReport& r) override {
    const PlannerOutput& out = *r.output;
    msg::PlannerStatus st;
    st.device_id(*r.device_id);
    st.mode(static_cast<msg::PlannerMode>(r.mode));
    st.position_error(toMsg(r.position_error));
    st.requested_velocity(toMsg(out.requested_velocity));
    st.commanded_velocity(toMsg(out.commanded_velocity));
    st.axis(toMsg(out.axis));
    st.omega(out.omega);
    st.omega_unlimited(out.omega_unlimited);
    st.step_out_limited(out.step_out_limited);
    status_.write(st);
  }
  void count(const char* counter) override { node_.count(counter); }
  void error(const std::string& message) override { node_.reportError(message); }
  void info(const std::string& message) override { spdlog::info("field-planner: {}", message); }

 private:
  dds::Node& node_;
  dds::Writer<msg::RotatingFieldSetpoint>& setpoints_;
  dds::Writer<msg::PlannerStatus>& status_;
};

}  // namespace

int run(int argc, char** argv) {
  CLI::App app{"rotamag field planner: velocity commands -> rotating-field setpoints (seed ch.2)"};
  std::string config_path = configPath("planner.yaml");
  app.add_option("--config", config_path, "planner YAML file");
  const int64_t started_unix_s = static_cast<int64_t>(std::time(nullptr));  // seniority (planner_seniority.h)
  bool standby = false;
  app.add_flag("--standby", standby,
               "hot standby: steer beside the primary, the drive follows it until the primary is lost "
               "(docs/reliability.md \"Hot standby\")");
  bool realtime = false;
  app.add_flag("--realtime", realtime, "run the planner and its middleware threads under SCHED_FIFO where permitted");
  CLI11_PARSE(app, argc, argv);
  try {
    // --realtime on the wall clock (issue 12): set before the participant exists, so its receive threads inherit it.
    // The drive's watchdog allows 4 setpoint periods (80 ms): a planner queued behind the plant or the renderer on a
    // loaded machine must not be what trips it.
    if (realtime && !dds::simulatedClockFromEnvironment()) {
      std::string why;
      if (!tryRealtime(60, why)) spdlog::warn("field-planner: --realtime: {}; running with normal scheduling", why);
      else spdlog::info("field-planner: SCHED_FIFO priority 60{}", why.empty() ? ", memory locked" : " (" + why + ")");
    }
    if (plannerRig(config_path) == "magnet") return runMagnetPlanner(config_path);
  } catch (const std::exception& e) {
    spdlog::error("field-planner: {}", e.what());
    return 2;
  }
  PlannerConfig config;
  try {
    config = loadPlannerConfig(config_path);
  } catch (const std::exception& e) {
    spdlog::error("field-planner: {}", e.what());
    return 2;
  }

  dds::shutdown::install();
  try {
    dds::Node node(standby ? "field-planner-standby" : "field-planner");
    dds::ServiceClock clock(node);  // model time when ROTAMAG_CLOCK=sim, else the wall: every time below reads it
    Clock& clk = clock.get();
    std::mutex mutex;  // guards the planner (DDS callbacks vs the loop)
    FieldPlanner planner(config, clk.nowNs());
    for (const auto& d : config.devices) {
      spdlog::info("field-planner: device {} d11={:.4g} d22={:.4g} e11={:.4g} W={:.4g} N step-out {:.4g} rad/s",
                   d.device_id, d.mobility.d11, d.mobility.d22, d.mobility.e11, d.weight, d.step_out_frequency);
      spdlog::info("field-planner: device {} closed loop: {}", d.device_id, planner.gains(d.device_id).summary);
    }
    // closed_loop.step_on_pose: a pose for a device in position mode wakes the loop for a control step at
    // once, so the setpoint reflects the newest frame without waiting up to 1/rate_hz (end-to-end latency).
    bool pose_pending = false;

    auto setpoint_writer = node.makeWriter<msg::RotatingFieldSetpointPubSubType>(dds::topic::kFieldSetpoint, "setpoint");
    auto status_writer = node.makeWriter<msg::PlannerStatusPubSubType>(dds::topic::kPlannerStatus, "stream");
    // Seniority decides who steers (exclusive ownership on the setpoint topic): a restarted planner is junior.
    const uint32_t strength = plannerOwnershipStrength(started_unix_s, !standby);
    if (!setpoint_writer->setOwnershipStrength(strength))
      throw std::runtime_error("cannot set the setpoint writer's ownership strength");
    spdlog::info("field-planner: {} (ownership strength {}; the longest-running planner steers)",
                 standby ? "standby" : "primary", strength);
    NodeSink sink(node, *setpoint_writer, *status_writer);
    dds::OperatorAckWriter acks(node, msg::RESPONDER_PLANNER);  // answers commands with a command_id (issue 11)

    // Duplicates and replays change nothing (rotamag/dds/sequence_guard.h; counted stale_seq:<topic>).
    dds::SequenceGuard velocity_seq(node, dds::topic::kVelocityCommand), goal_seq(node, dds::topic::kPositionGoal),
        control_seq(node, dds::topic::kDriveControl);
    auto velocity_reader = node.makeReader<msg::VelocityCommandPubSubType>(
        dds::topic::kVelocityCommand, "command", [&](const msg::VelocityCommand& cmd, const auto& info) {
          if (!velocity_seq.fresh(info, cmd.header().seq())) return;
          if (node.dropIfWrittenBeforeStart(info, "velocity command")) return;
          std::lock_guard<std::mutex> lock(mutex);
          const CommandResult r = planner.velocityCommand(cmd.device_id().to_string(), fromMsg(cmd.velocity()), sink,
                                                          {cmd.timeout(), clk.nowNs()});
          acks.answer(cmd.command_id(), "velocity", r.accepted, r.reason);
        });
    auto pose_reader = node.makeReader<msg::DevicePosePubSubType>(
        dds::topic::kDevicePose, "stream", [&](const msg::DevicePose& p, const auto&) {
          std::lock_guard<std::mutex> lock(mutex);
          const Vec3 axis = fromMsg(p.axis());
          if (planner.pose(p.device_id().to_string(), fromMsg(p.position()), p.frame_stamp_ns(), clk.nowNs(), sink,
                           p.axis_valid() ? &axis : nullptr)) {
            pose_pending = true;
            clk.wake();
          }
        });
    auto goal_reader = node.makeReader<msg::PositionGoalPubSubType>(
        dds::topic::kPositionGoal, "command", [&](const msg::PositionGoal& g, const auto& info) {
          if (!goal_seq.fresh(info, g.header().seq())) return;
          if (node.dropIfWrittenBeforeStart(info, "position goal")) return;
          std::lock_guard<std::mutex> lock(mutex);
          std::vector<GoalWaypoint> wps;
          wps.reserve(g.waypoints().size());
          for (const auto& w : g.waypoints()) wps.push_back({fromMsg(w.position()), w.speed()});
          const CommandResult r =
              planner.goal(g.device_id().to_string(), wps, g.tolerance(), g.hold_last(), clk.nowNs(), sink);
          acks.answer(g.command_id(), wps.empty() ? "cancel" : "goal", r.accepted, r.reason);
        });
    auto control_reader = node.makeReader<msg::DriveControlPubSubType>(
        dds::topic::kDriveControl, "command", [&](const msg::DriveControl& c, const auto& info) {
          if (!control_seq.fresh(info, c.header().seq()) || c.enable() ||
              node.dropIfWrittenBeforeStart(info, "stop"))
            return;
          std::lock_guard<std::mutex> lock(mutex);
          planner.stopAll(sink);  // motion resumes only on a new command
        });

    node.setState(dds::HealthState::kOk);
    clock.join();  // lock-step: the plant waits for this loop at every tick
    while (!dds::shutdown::requested()) {
      int64_t next_tick = 0;
      bool pending = false;
      {
        std::lock_guard<std::mutex> lock(mutex);
        pending = pose_pending;
        next_tick = planner.nextTickNs();
      }
      // A pose arriving meanwhile wakes the clock (the wake is kept until this sleep), so none is missed.
      if (!pending) clk.sleepUntil(next_tick);
      if (dds::shutdown::requested()) break;
      std::lock_guard<std::mutex> lock(mutex);
      pending = pending || pose_pending;  // a pose that woke the sleep
      pose_pending = false;
      const int64_t now = clk.nowNs();
      if (now < planner.nextTickNs() && !pending) continue;  // woken early without a pose step to do
      planner.step(now, sink);
    }
    node.setState(dds::HealthState::kStopping);
  } catch (const std::exception& e) {
    spdlog::error("field-planner: {}", e.what());
    return 1;
  }
  return 0;
}

}  // namespace rotamag

int main(int argc, char** argv) { return rotamag::run(argc, argv); }
