// rotamag-field-planner: operator velocity commands -> seed ch.2 algorithm -> rotating-field setpoints.
// DDS adapter around rotamag_planner (which holds the logic and is tested without DDS).
#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "rotamag/config/coil_config.h"
#include "rotamag/control/path_follower.h"
#include "rotamag/dds/msg_convert.h"
#include "rotamag/dds/node.h"
#include "rotamag/dds/sim_clock.h"
#include "rotamag/msg/coilPubSubTypes.h"
#include "rotamag/msg/devicePubSubTypes.h"
#include "rotamag/planner/planner_config.h"

namespace rotamag {
namespace {

using dds::toMsg;
using dds::fromMsg;

}  // namespace

int run(int argc, char** argv) {
  CLI::App app{"rotamag field planner: velocity commands -> rotating-field setpoints (seed ch.2)"};
  std::string config_path = configPath("planner.yaml");
  app.add_option("--config", config_path, "planner YAML file");
  CLI11_PARSE(app, argc, argv);

  PlannerConfig config;
  try {
    config = loadPlannerConfig(config_path);
  } catch (const std::exception& e) {
    spdlog::error("field-planner: {}", e.what());
    return 2;
  }

  dds::shutdown::install();
  try {
    dds::Node node("field-planner");
    dds::ServiceClock clock(node);  // model time when ROTAMAG_CLOCK=sim, else the wall: every time below reads it
    Clock& clk = clock.get();
    std::mutex mutex;  // guards planners (DDS callbacks vs the loop)
    std::map<std::string, VelocityPlanner> planners;
    // Closed loop (position goals and paths) per device, on localized poses.
    struct Tracking {
      PathFollower follower;
      bool has_pose = false;
      Vec3 position = Vec3::Zero();
      int64_t pose_time_ns = 0;     // on the process clock
      int64_t frame_stamp_ns = 0;   // of the latest pose: carried into setpoints (end-to-end latency)
      bool position_mode = false;
      bool hold_last = true;        // of the current goal: false = stop commanding motion once arrived
      int64_t last_step_ns = 0;     // of this device's planner (dt of the next step)
    };
    std::map<std::string, Tracking> tracking;
    for (const auto& d : config.devices) {
      tracking.emplace(d.device_id, Tracking{PathFollower(config.closed_loop)});
      planners.emplace(d.device_id, VelocityPlanner(d, config.limits));
      spdlog::info("field-planner: device {} d11={:.4g} d22={:.4g} e11={:.4g} W={:.4g} N step-out {:.4g} rad/s",
                   d.device_id, d.mobility.d11, d.mobility.d22, d.mobility.e11, d.weight, d.step_out_frequency);
    }
    bool send_disable = false;
    // closed_loop.step_on_pose: a pose for a device in position mode wakes the loop for a control step at
    // once, so the setpoint reflects the newest frame without waiting up to 1/rate_hz (end-to-end latency).
    bool pose_pending = false;

    auto setpoint_writer = node.makeWriter<msg::RotatingFieldSetpointPubSubType>(dds::topic::kFieldSetpoint, "setpoint");
    auto status_writer = node.makeWriter<msg::PlannerStatusPubSubType>(dds::topic::kPlannerStatus, "stream");

    auto velocity_reader = node.makeReader<msg::VelocityCommandPubSubType>(
        dds::topic::kVelocityCommand, "command", [&](const msg::VelocityCommand& cmd, const auto&) {
          std::lock_guard<std::mutex> lock(mutex);
          auto it = planners.find(cmd.device_id().to_string());
          if (it == planners.end()) {
            node.count("rejected_commands");
            node.reportError("velocity command for unknown device '" + cmd.device_id().to_string() + "'");
            return;
          }
          try {
            it->second.setRequestedVelocity(fromMsg(cmd.velocity()));
            auto& tr = tracking.at(it->first);
            tr.position_mode = false;  // an operator velocity overrides a path
            tr.follower.clear();
            node.count("velocity_commands");
          } catch (const std::exception& e) {
            node.count("rejected_commands");
            node.reportError(std::string("velocity command rejected: ") + e.what());
          }
        });
    auto pose_reader = node.makeReader<msg::DevicePosePubSubType>(
        dds::topic::kDevicePose, "stream", [&](const msg::DevicePose& p, const auto&) {
          std::lock_guard<std::mutex> lock(mutex);
          auto it = tracking.find(p.device_id().to_string());
          if (it == tracking.end()) return;
          const Vec3 pos = fromMsg(p.position());
          if (!pos.allFinite()) {
            node.count("rejected_poses");
            return;
          }
          it->second.has_pose = true;
          it->second.position = pos;
          it->second.pose_time_ns = clk.nowNs();
          it->second.frame_stamp_ns = p.frame_stamp_ns();
          node.count("poses");
          if (config.step_on_pose && it->second.position_mode && it->first == config.active_device) {
            pose_pending = true;
            clk.wake();
          }
        });
    auto goal_reader = node.makeReader<msg::PositionGoalPubSubType>(
        dds::topic::kPositionGoal, "command", [&](const msg::PositionGoal& g, const auto&) {
          std::lock_guard<std::mutex> lock(mutex);
          const std::string id = g.device_id().to_string();
          auto it = tracking.find(id);
          if (it == tracking.end()) {
            node.count("rejected_commands");
            node.reportError("position goal for unknown device '" + id + "'");
            return;
          }
          Tracking& tr = it->second;
          VelocityPlanner& vp = planners.at(id);
          if (g.waypoints().empty()) {  // cancel: stop commanding motion
            tr.position_mode = false;
            tr.follower.clear();
            vp.stop();
            send_disable = true;
            node.count("goals_cancelled");
            return;
          }
          const double age = (clk.nowNs() - tr.pose_time_ns) * 1e-9;
          if (!tr.has_pose || age > config.localization_timeout) {
            node.count("rejected_commands");
            node.reportError("position goal for '" + id + "' rejected: no localized pose (closed loop needs rotamag/device/pose)");
            return;
          }
          std::vector<PathWaypoint> wps;
          for (const auto& w : g.waypoints()) wps.push_back({fromMsg(w.position()), w.speed()});
          try {
            tr.follower.setPath(wps, tr.position, g.tolerance());
            vp.setRequestedVelocity(Vec3::Zero());
            tr.position_mode = true;
            tr.hold_last = g.hold_last();
            node.count("goals");
          } catch (const std::exception& e) {
            node.count("rejected_commands");
            node.reportError(std::string("position goal rejected: ") + e.what());
          }
        });
    auto control_reader = node.makeReader<msg::DriveControlPubSubType>(
        dds::topic::kDriveControl, "command", [&](const msg::DriveControl& c, const auto&) {
          if (c.enable()) return;
          std::lock_guard<std::mutex> lock(mutex);
          for (auto& [id, p] : planners) p.stop();  // motion resumes only on a new command
          for (auto& [id, t] : tracking) {
            t.position_mode = false;
            t.follower.clear();
          }
          send_disable = true;
          node.count("stops");
        });

    node.setState(dds::HealthState::kOk);
    clock.join();  // lock-step: the plant waits for this loop at every tick
    const int64_t period = static_cast<int64_t>(1e9 / config.rate_hz);
    const int64_t start = clk.nowNs();
    for (auto& [id, t] : tracking) t.last_step_ns = start;
    int64_t next_tick = start + period;
    while (!dds::shutdown::requested()) {
      bool pending = false;
      {
        std::lock_guard<std::mutex> lock(mutex);
        pending = pose_pending;
      }
      // A pose arriving meanwhile wakes the clock (the wake is kept until this sleep), so none is missed.
      if (!pending) clk.sleepUntil(next_tick);
      if (dds::shutdown::requested()) break;
      std::unique_lock<std::mutex> lock(mutex);
      pose_pending = false;
      const int64_t now = clk.nowNs();
      const bool tick = now >= next_tick;  // the periodic step (status, velocity mode, timeouts)
      if (tick) next_tick = std::max(next_tick + period, now + period / 4);

      for (auto& [id, planner] : planners) {
        if (!tick && id != config.active_device) continue;  // a pose step serves the active device only
        const bool was_active = planner.output().active;
        Tracking& tr = tracking.at(id);
        const double dt = (now - tr.last_step_ns) * 1e-9;
        tr.last_step_ns = now;
        Vec3 position_error = Vec3::Zero();
        if (tr.position_mode) {
          const double age = (now - tr.pose_time_ns) * 1e-9;
          if (age > config.localization_timeout) {
            // Loss of localization: stop commanding motion, drive to its safe state; resume only on a new command.
            tr.position_mode = false;
            tr.follower.clear();
            planner.stop();
            send_disable = true;
            node.count("localization_lost");
            node.reportError("localization lost for '" + id + "': no pose for " + std::to_string(age) +
                             " s; motion stopped until a new command");
          } else {
            try {
              const PathFollowerOutput& f = tr.follower.step(tr.position, dt);
              position_error = f.error;
              if (f.arrived && !tr.hold_last) {
                // Goal reached and not to be held: stop commanding motion (the drive goes to zero).
                tr.position_mode = false;
                tr.follower.clear();
                planner.stop();
                send_disable = true;
                node.count("goals_reached");
                spdlog::info("field-planner: '{}' reached its goal; not holding (hold_last = false)", id);
              } else {
                planner.setRequestedVelocity(f.velocity);
              }
            } catch (const std::exception& e) {
              node.reportError(std::string("closed loop: ") + e.what());
              tr.position_mode = false;
              tr.follower.clear();
              planner.stop();
              send_disable = true;
            }
          }
        }
        PlannerOutput out;
        try {
          out = planner.step(dt);
        } catch (const std::exception& e) {
          node.reportError(std::string("planner step failed: ") + e.what());
          planner.stop();
          continue;
        }
        // Status at the planner rate while active, and at once when activity changes (a pose step may stop).
        if ((tick && (was_active || out.active)) || was_active != out.active) {
          msg::PlannerStatus st;
          st.device_id(id);
          st.mode(out.active ? (tr.position_mode ? 2 : 1) : 3);
          st.position_error(toMsg(position_error));
          st.requested_velocity(toMsg(out.requested_velocity));
          st.commanded_velocity(toMsg(out.commanded_velocity));
          st.axis(toMsg(out.axis));
          st.omega(out.omega);
          st.omega_unlimited(out.omega_unlimited);
          st.step_out_limited(out.step_out_limited);
          status_writer->write(st);
        }
        if (id != config.active_device) continue;
        if (out.active) {
          msg::RotatingFieldSetpoint sp;
          sp.device_id(id);
          sp.axis(toMsg(out.axis));
          sp.angular_velocity(out.omega);
          sp.magnitude(planner.calibration().field_magnitude);
          sp.phase_reference(toMsg(Vec3::Zero()));
          sp.enable(true);
          sp.source_frame_stamp_ns(tr.position_mode ? tr.frame_stamp_ns : 0);
          setpoint_writer->write(sp);
          if (out.step_out_limited) node.count("step_out_limited_ticks");
        } else if (send_disable) {
          msg::RotatingFieldSetpoint sp;
          sp.device_id(id);
          sp.axis(toMsg(Vec3::UnitZ()));
          sp.angular_velocity(0);
          sp.magnitude(0);
          sp.phase_reference(toMsg(Vec3::Zero()));
          sp.enable(false);
          setpoint_writer->write(sp);
          send_disable = false;
        }
      }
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
