#pragma once
// The field planner for the permanent-magnet rig (seed ch.4 and 5), DDS-free like FieldPlanner: an operator's
// magnet task (where the magnet goes, which way the field at the device turns, how fast the magnet spins) and the
// localized device position become magnet setpoints for the actuator-motor drive, at rate_hz.
//   placement relative   - the magnet is held at a fixed offset from the device (fig.6: p = [0, 0, -125] mm);
//             trajectory - the magnet follows an open-loop path independent of the device (fig.7(b));
//             fixed_axis - the spin axis is fixed, the position solved from eq 13 (fig.8).
//   In the first two the spin axis is re-solved from eq 5 at every step from the localized device position and
//   the magnet's measured position (rotamag/magnet/state), so the field at the device keeps the commanded axis
//   while the magnet moves.
//   field axis: given, or from the motion the task asks for (a direction, or the tangent of a path such as a
//   lumen's centreline) through the device model's inverse (DeviceModel::fieldRotationFor: a rolling sphere
//   rolls about n x v, a threaded capsule screws along its axis).
//   spin: constant (capped by the synchronous limit of eq 20 for the device's drag unless the task allows
//   step-out), the ch.5 law at a given mean rate, or the ch.5 law with its gain searched online
//   (lateral_gain_search.h).
// Time is injected (nanoseconds, the caller's clock); single-threaded like FieldPlanner.
#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "rotamag/device/device_model.h"
#include "rotamag/planner/command_result.h"
#include "rotamag/planner/lateral_gain_search.h"
#include "rotamag/planner/magnet_placement.h"
#include "rotamag/planner/magnet_trajectory.h"

namespace rotamag {

// idl/magnet.idl MagnetPlacement and SpinProfile, value for value (static_asserts in the DDS adapter).
enum class MagnetPlacement : uint8_t { kRelative = 0, kTrajectory = 1, kFixedAxis = 2 };
enum class SpinProfile : uint8_t { kConstant = 0, kLateralLaw = 1, kLateralSearch = 2 };

struct MagnetTask {
  std::string device_id;
  MagnetPlacement placement = MagnetPlacement::kRelative;
  Vec3 field_axis = Vec3::Zero();      // commanded w_h (unit); zero = from the motion (direction or path)
  Vec3 direction = Vec3::Zero();       // the device's desired motion (world) when no path is given
  std::vector<Vec3> path;              // the device's path (e.g. a lumen centreline), >= 2 points: direction = its
                                       // tangent at the device toward the end; reaching the end ends the task
  Vec3 offset = Vec3::Zero();          // relative: p, the device relative to the magnet [m]
  std::vector<TrajectoryWaypoint> trajectory;  // trajectory: the magnet's path
  Vec3 actuator_axis = Vec3::Zero();   // fixed_axis: the spin axis (either sense may be used)
  double distance = 0;                 // fixed_axis: |p| [m]
  double spin_rate = 0;                // |w_a| [rad/s]: constant rate, the law's mean rate, or the search's ceiling
  SpinProfile profile = SpinProfile::kConstant;
  bool allow_step_out = false;         // constant: spin above the eq 20 limit on purpose
  double duration = 0;                 // [s] the task ends after this (0: runs until the path ends or a cancel)
  bool enable = true;                  // false: cancel, the drive retracts
};

struct MagnetPlannerConfig {
  double rate_hz = 50;
  std::string active_device;
  std::shared_ptr<const device::DeviceModel> device;  // the active device's model (its type's inverse, drag)
  double actuator_moment = 12.7;       // |m_a| [A m^2] (ch.4 sec. III fit)
  PlacementLimits limits;              // the arm's box (its floor), the cameras' lines of sight
  double sync_margin = 0.9;            // constant spin <= sync_margin * eq 20
  double localization_timeout = 0.5;   // [s]
  double magnet_state_timeout = 0.2;   // [s] older magnet states are not used for eq 5 (the target is)
  double path_end_tolerance = 2e-3;    // [m] the path's end counts as reached within this
  double path_lookahead = 0.05;        // [m] off the path, aim at the path this far ahead (steers back onto it)
  LateralSearchConfig lateral_search;

  void validate() const;               // throws std::invalid_argument / ConfigError naming the key
};

struct MagnetPlannerSetpoint {
  const std::string* device_id = nullptr;
  Vec3 magnet_position = Vec3::Zero();
  Vec3 rotation_axis = Vec3::UnitX();
  double angular_velocity = 0;         // >= 0 about rotation_axis; for the law its mean rate
  bool lateral_law = false;            // the drive spins by ch.5 eq 3
  Vec3 device_position = Vec3::Zero(); // the law's reference direction (magnet -> device)
  bool enable = false;
  int64_t source_frame_stamp_ns = 0;
};

struct MagnetPlannerStatus {
  const std::string* device_id = nullptr;
  bool active = false;                 // a task is running
  MagnetPlacement placement = MagnetPlacement::kRelative;
  SpinProfile profile = SpinProfile::kConstant;
  Vec3 field_axis = Vec3::Zero();      // commanded w_h
  double field_axis_error = 0;         // [rad] angle between w_h and the forward map (eq 6) of the commanded spin
                                       // axis at the magnet's measured position (0 without a measured state)
  Vec3 magnet_target = Vec3::Zero();
  double spin_rate = 0;                // commanded [rad/s]
  double sync_limit = 0;               // eq 20 at the target [rad/s]
  bool spin_limited = false;           // the constant rate was capped by sync_limit
  int candidates = 0, feasible = 0;    // fixed axis
  int step_outs = 0;                   // lateral search back-offs
  double measured_speed = 0;           // [m/s] along the motion, over the search window
  double expected_speed = 0;           // [m/s] a synchronous device at the commanded mean rate
  std::string note;
};

class MagnetPlannerSink {
 public:
  virtual ~MagnetPlannerSink() = default;
  virtual void setpoint(const MagnetPlannerSetpoint& sp) = 0;
  virtual void status(const MagnetPlannerStatus& st) = 0;
  virtual void count(const char* counter) = 0;
  virtual void error(const std::string& message) = 0;
  virtual void info(const std::string& /*message*/) {}
};

class MagnetPlanner {
 public:
  MagnetPlanner(MagnetPlannerConfig config, int64_t now_ns);  // throws on a bad config

  // Returns the answer (the operator's acknowledgement); rejected, it reports why and nothing changes.
  CommandResult task(const MagnetTask& task, int64_t now_ns, MagnetPlannerSink& sink);
  void pose(const std::string& device_id, const Vec3& position, int64_t frame_stamp_ns, int64_t now_ns);
  void magnetState(const Vec3& position, int64_t now_ns);
  void stopAll(MagnetPlannerSink& sink);  // DriveControl enable = false

  void step(int64_t now_ns, MagnetPlannerSink& sink);
  int64_t nextTickNs() const { return next_tick_ns_; }
  bool active() const { return active_; }
  const MagnetPlannerConfig& config() const { return config_; }
  // Drag the constant-spin limit uses: c = |m_d| |B| / stepOutRate(|B|) of the device model (ch.4 eq 18).
  double rotationalDrag() const { return drag_; }
  // Device travel per radian of field rotation for a direction [m/rad] (the model's inverse).
  double travelPerRadian(const Vec3& direction) const;

 private:
  void finish(MagnetPlannerSink& sink, const std::string& why, bool as_error);
  Vec3 pathDirection(const Vec3& device, bool& at_end) const;

  MagnetPlannerConfig config_;
  double m_d_ = 0, drag_ = 0;
  int64_t period_ns_ = 0, next_tick_ns_ = 0;
  bool active_ = false;
  bool send_disable_ = false;
  MagnetTask task_;
  MagnetTrajectory trajectory_;
  LateralGainSearch search_;
  int64_t task_start_ns_ = 0, last_step_ns_ = 0;
  bool has_pose_ = false;
  Vec3 device_ = Vec3::Zero();
  int64_t pose_ns_ = 0, frame_stamp_ns_ = 0;
  std::deque<std::pair<int64_t, Vec3>> history_;  // recent device positions (the search's speed window)
  bool has_magnet_ = false;
  Vec3 magnet_ = Vec3::Zero();
  int64_t magnet_ns_ = 0;
  Vec3 last_field_axis_ = Vec3::UnitX();
  bool has_fixed_ = false;          // fixed axis: the branch of eq 13 solutions the magnet is on
  Vec3 last_fixed_ = Vec3::Zero();
};

}  // namespace rotamag
