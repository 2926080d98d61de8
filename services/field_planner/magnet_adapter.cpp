#include "magnet_adapter.h"

#include <mutex>
#include <vector>

#include <spdlog/spdlog.h>

#include "rotamag/dds/sequence_guard.h"
#include "rotamag/dds/msg_convert.h"
#include "rotamag/dds/node.h"
#include "rotamag/dds/operator_ack.h"
#include "rotamag/dds/sim_clock.h"
#include "rotamag/msg/coilPubSubTypes.h"
#include "rotamag/msg/devicePubSubTypes.h"
#include "rotamag/msg/magnetPubSubTypes.h"
#include "rotamag/planner/magnet_planner.h"
#include "rotamag/planner/magnet_planner_config.h"

namespace rotamag {
namespace {

using dds::fromMsg;
using dds::toMsg;

static_assert(static_cast<int>(MagnetPlacement::kRelative) == msg::PLACEMENT_RELATIVE &&
                  static_cast<int>(MagnetPlacement::kTrajectory) == msg::PLACEMENT_TRAJECTORY &&
                  static_cast<int>(MagnetPlacement::kFixedAxis) == msg::PLACEMENT_FIXED_AXIS,
              "MagnetPlacement (planner library) and msg::MagnetPlacement (idl/magnet.idl) differ");
static_assert(static_cast<int>(SpinProfile::kConstant) == msg::SPIN_PROFILE_CONSTANT &&
                  static_cast<int>(SpinProfile::kLateralLaw) == msg::SPIN_PROFILE_LATERAL_LAW &&
                  static_cast<int>(SpinProfile::kLateralSearch) == msg::SPIN_PROFILE_LATERAL_SEARCH,
              "SpinProfile (planner library) and msg::SpinProfile (idl/magnet.idl) differ");

class MagnetNodeSink : public MagnetPlannerSink {
 public:
  MagnetNodeSink(dds::Node& node, dds::Writer<msg::MagnetSetpoint>& setpoints,
                 dds::Writer<msg::MagnetPlannerStatus>& status)
      : node_(node), setpoints_(setpoints), status_(status) {}

  void setpoint(const MagnetPlannerSetpoint& p) override {
    msg::MagnetSetpoint sp;
    sp.device_id(*p.device_id);
    sp.position(toMsg(p.magnet_position));
    sp.rotation_axis(toMsg(p.rotation_axis));
    sp.angular_velocity(p.angular_velocity);
    sp.speed_law(p.lateral_law ? msg::SPEED_LAW_LATERAL_FORCE : msg::SPEED_LAW_CONSTANT);
    sp.device_position(toMsg(p.device_position));
    sp.device_position_valid(p.enable);
    sp.enable(p.enable);
    sp.source_frame_stamp_ns(p.source_frame_stamp_ns);
    setpoints_.write(sp);
  }
  void status(const MagnetPlannerStatus& s) override {
    msg::MagnetPlannerStatus st;
    st.device_id(*s.device_id);
    st.active(s.active);
    st.placement(static_cast<msg::MagnetPlacement>(s.placement));
    st.profile(static_cast<msg::SpinProfile>(s.profile));
    st.field_axis(toMsg(s.field_axis));
    st.field_axis_error(s.field_axis_error);
    st.magnet_target(toMsg(s.magnet_target));
    st.spin_rate(s.spin_rate);
    st.sync_limit(s.sync_limit);
    st.spin_limited(s.spin_limited);
    st.candidates(s.candidates);
    st.feasible(s.feasible);
    st.step_outs(s.step_outs);
    st.measured_speed(s.measured_speed);
    st.expected_speed(s.expected_speed);
    st.note(s.note.substr(0, 128));
    status_.write(st);
  }
  void count(const char* counter) override { node_.count(counter); }
  void error(const std::string& message) override {
    spdlog::warn("field-planner: {}", message);
    node_.reportError(message);
  }
  void info(const std::string& message) override { spdlog::info("field-planner: {}", message); }

 private:
  dds::Node& node_;
  dds::Writer<msg::MagnetSetpoint>& setpoints_;
  dds::Writer<msg::MagnetPlannerStatus>& status_;
};

MagnetTask fromMsg(const msg::MagnetTask& m) {
  MagnetTask t;
  t.device_id = m.device_id().to_string();
  // Out-of-range enum values pass through and are rejected by MagnetPlanner::task.
  t.placement = static_cast<MagnetPlacement>(static_cast<int>(m.placement()));
  t.field_axis = fromMsg(m.field_axis());
  t.direction = fromMsg(m.direction());
  for (const auto& p : m.path()) t.path.push_back(fromMsg(p));
  t.offset = fromMsg(m.offset());
  for (const auto& w : m.trajectory()) t.trajectory.push_back({fromMsg(w.position()), w.speed()});
  t.actuator_axis = fromMsg(m.actuator_axis());
  t.distance = m.distance();
  t.spin_rate = m.spin_rate();
  t.profile = static_cast<SpinProfile>(static_cast<int>(m.profile()));
  t.allow_step_out = m.allow_step_out();
  t.duration = m.duration();
  t.enable = m.enable();
  return t;
}

}  // namespace

int runMagnetPlanner(const std::string& config_path) {
  MagnetPlannerConfig config;
  try {
    config = loadMagnetPlannerConfig(config_path);
  } catch (const std::exception& e) {
    spdlog::error("field-planner: {}", e.what());
    return 2;
  }
  dds::shutdown::install();
  try {
    dds::Node node("field-planner");
    dds::ServiceClock clock(node);
    Clock& clk = clock.get();
    std::mutex mutex;
    MagnetPlanner planner(config, clk.nowNs());
    spdlog::info("field-planner: magnet rig, device {} (|m_d| {:.4g} A m^2, drag {:.4g} N m s), |m_a| {:.4g} A m^2",
                 config.active_device, config.device->dynamics().dipole.norm(), planner.rotationalDrag(),
                 config.actuator_moment);
    auto setpoint_writer = node.makeWriter<msg::MagnetSetpointPubSubType>(dds::topic::kMagnetSetpoint, "setpoint");
    auto status_writer =
        node.makeWriter<msg::MagnetPlannerStatusPubSubType>(dds::topic::kMagnetPlannerStatus, "stream");
    MagnetNodeSink sink(node, *setpoint_writer, *status_writer);
    dds::OperatorAckWriter acks(node, msg::RESPONDER_PLANNER);  // answers commands with a command_id (issue 11)

    // Duplicates and replays change nothing (rotamag/dds/sequence_guard.h; counted stale_seq:<topic>).
    dds::SequenceGuard task_seq(node, dds::topic::kMagnetTask), control_seq(node, dds::topic::kDriveControl);
    auto task_reader = node.makeReader<msg::MagnetTaskPubSubType>(
        dds::topic::kMagnetTask, "command", [&](const msg::MagnetTask& t, const auto& info) {
          if (!task_seq.fresh(info, t.header().seq())) return;
          if (node.dropIfWrittenBeforeStart(info, "magnet task")) return;
          std::lock_guard<std::mutex> lock(mutex);
          const CommandResult r = planner.task(fromMsg(t), clk.nowNs(), sink);
          acks.answer(t.command_id(), t.enable() ? "magnet_task" : "magnet_cancel", r.accepted, r.reason);
        });
    auto pose_reader = node.makeReader<msg::DevicePosePubSubType>(
        dds::topic::kDevicePose, "stream", [&](const msg::DevicePose& p, const auto&) {
          std::lock_guard<std::mutex> lock(mutex);
          planner.pose(p.device_id().to_string(), fromMsg(p.position()), p.frame_stamp_ns(), clk.nowNs());
        });
    auto magnet_reader = node.makeReader<msg::MagnetStatePubSubType>(
        dds::topic::kMagnetState, "stream", [&](const msg::MagnetState& s, const auto&) {
          std::lock_guard<std::mutex> lock(mutex);
          planner.magnetState(fromMsg(s.position()), clk.nowNs());
        });
    auto control_reader = node.makeReader<msg::DriveControlPubSubType>(
        dds::topic::kDriveControl, "command", [&](const msg::DriveControl& c, const auto& info) {
          if (!control_seq.fresh(info, c.header().seq()) || c.enable() ||
              node.dropIfWrittenBeforeStart(info, "stop"))
            return;
          std::lock_guard<std::mutex> lock(mutex);
          planner.stopAll(sink);
        });

    node.setState(dds::HealthState::kOk);
    clock.join();
    while (!dds::shutdown::requested()) {
      int64_t next_tick = 0;
      {
        std::lock_guard<std::mutex> lock(mutex);
        next_tick = planner.nextTickNs();
      }
      clk.sleepUntil(next_tick);
      if (dds::shutdown::requested()) break;
      std::lock_guard<std::mutex> lock(mutex);
      planner.step(clk.nowNs(), sink);
    }
    node.setState(dds::HealthState::kStopping);
  } catch (const std::exception& e) {
    spdlog::error("field-planner: {}", e.what());
    return 1;
  }
  return 0;
}

}  // namespace rotamag
