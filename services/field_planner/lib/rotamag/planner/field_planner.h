#pragma once
// The field planner's logic, DDS-free (issue 8): operator velocity commands, position goals and paths on
// localized poses, stops, localization timeouts and arrival, per device, turned into rotating-field setpoints
// for the active device (seed ch.2: one uniform field serves one device) and planner status for every device.
// Time is injected (nanoseconds on the caller's clock: model time in lock-step, else the wall); outputs go
// to a PlannerSink, so the DDS adapter (services/field_planner/main.cpp) only wires topics, and tests drive
// it with plain calls. Single-threaded: the caller serialises inputs and steps.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "rotamag/control/path_follower.h"
#include "rotamag/planner/command_result.h"
#include "rotamag/planner/device_gains.h"
#include "rotamag/planner/planner_config.h"
#include "rotamag/planner/velocity_planner.h"

namespace rotamag {

// PlannerStatus.mode (idl/device.idl).
enum class PlannerMode : uint8_t { kIdle = 0, kVelocity = 1, kPosition = 2, kStopped = 3 };

struct PlannerSetpoint {
  const std::string* device_id = nullptr;   // valid during the sink call
  Vec3 axis = Vec3::UnitZ();                // unit
  double omega = 0;                         // signed [rad/s]
  double magnitude = 0;                     // [T]
  bool enable = false;                      // false: drive to the safe state (zero field)
  int64_t source_frame_stamp_ns = 0;        // the camera frame the setpoint answers (0 in velocity mode)
};

struct PlannerStatusReport {
  const std::string* device_id = nullptr;
  PlannerMode mode = PlannerMode::kStopped;
  Vec3 position_error = Vec3::Zero();
  const PlannerOutput* output = nullptr;
};

class PlannerSink {
 public:
  virtual ~PlannerSink() = default;
  virtual void setpoint(const PlannerSetpoint& sp) = 0;
  virtual void status(const PlannerStatusReport& st) = 0;
  virtual void count(const char* counter) = 0;            // health counters ("goals", "rejected_commands", ...)
  virtual void error(const std::string& message) = 0;     // reported on health
  virtual void info(const std::string& /*message*/) {}
};

// An operator velocity command's lease (issue 11, teleop): with timeout > 0 the planner stops the motion (as on a
// cancel: the drive goes to zero) unless a newer command arrives within `timeout` of `now_ns` (the caller's
// clock). A gamepad's teleop sends one at its rate: killed, it stops the swimmer. 0 = hold until the next command.
struct VelocityLease {
  double timeout = 0;  // [s]
  int64_t now_ns = 0;
};

struct GoalWaypoint {
  Vec3 position = Vec3::Zero();
  double speed = 0;  // [m/s]; 0 = the follower's default speed
};

class FieldPlanner {
 public:
  // Throws ConfigError / std::invalid_argument on a bad configuration. `now_ns` starts the periodic steps.
  FieldPlanner(const PlannerConfig& config, int64_t now_ns);

  // Inputs. Each returns the answer (the operator's acknowledgement); rejected, it reports why and nothing changes.
  CommandResult velocityCommand(const std::string& device_id, const Vec3& velocity, PlannerSink& sink,
                                const VelocityLease& lease = {});
  // Returns true when a control step should run at once (a pose for the active device in position mode,
  // closed_loop.step_on_pose): the caller then calls step() without waiting for the next tick.
  // `axis`: the localized x_h, or nullptr when the pose has none.
  bool pose(const std::string& device_id, const Vec3& position, int64_t frame_stamp_ns, int64_t now_ns,
            PlannerSink& sink, const Vec3* axis = nullptr);
  // An empty waypoint list cancels (stops commanding motion, drive to zero).
  CommandResult goal(const std::string& device_id, const std::vector<GoalWaypoint>& waypoints, double tolerance,
                     bool hold_last, int64_t now_ns, PlannerSink& sink);
  // DriveControl enable = false: every device stops; motion resumes only on a new command.
  void stopAll(PlannerSink& sink);

  // A control step at `now_ns`: the periodic one when now_ns >= nextTickNs() (every device: status, velocity
  // mode, timeouts), otherwise a pose step for the active device only.
  void step(int64_t now_ns, PlannerSink& sink);
  int64_t nextTickNs() const { return next_tick_ns_; }

  bool knows(const std::string& device_id) const { return devices_.count(device_id) != 0; }
  const PlannerOutput& output(const std::string& device_id) const;
  bool positionMode(const std::string& device_id) const;
  const DeviceGains& gains(const std::string& device_id) const;  // throws std::out_of_range
  const std::string& activeDevice() const { return config_.active_device; }
  const PlannerConfig& config() const { return config_; }

 private:
  struct Device {
    Device(const DeviceCalibration& cal, const PlannerConfig& config);
    DeviceGains gains;            // closed-loop gains and axis rate for this device (device_gains.h)
    VelocityPlanner planner;
    PathFollower follower;
    bool has_pose = false;
    Vec3 position = Vec3::Zero();
    int64_t pose_time_ns = 0;     // when the latest pose arrived (caller's clock)
    int64_t frame_stamp_ns = 0;   // of the latest pose: carried into setpoints (end-to-end latency)
    bool has_axis = false;        // the latest pose localized x_h
    Vec3 axis = Vec3::UnitX();
    bool position_mode = false;
    bool hold_last = true;        // of the current goal: false = stop commanding motion once arrived
    int64_t last_step_ns = 0;     // dt of the next step
    bool reported_active = false; // activity in the last status (a change is reported at once)
    double lease_timeout = 0;     // [s] of the velocity command in force (0 = none)
    int64_t lease_start_ns = 0;   // when it arrived
  };

  void stopDevice(Device& d);
  void stepDevice(const std::string& id, Device& d, int64_t now_ns, bool tick, PlannerSink& sink);

  PlannerConfig config_;
  std::map<std::string, Device> devices_;
  int64_t period_ns_ = 0;
  int64_t next_tick_ns_ = 0;
  bool send_disable_ = false;   // a stop is owed to the drive (sent once, on the active device's next step)
};

}  // namespace rotamag
