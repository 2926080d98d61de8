#pragma once
// Closed-loop position control on top of the seed's open-loop velocity control (ch.2 sec.5: "it will be
// straightforward to incorporate the algorithm into a closed-loop position or velocity control system using
// sensor feedback, such as the image from an optical microscope").
//
// A virtual reference device moves along the waypoint polyline at each segment's speed, with its velocity
// changing at most at max_acceleration (it rounds corners instead of turning on the spot: seed ch.2
// sec.5 (iii), never ask for rapid pitch changes). The output velocity is the reference's velocity
// (feed-forward, already smooth) plus a PI correction on the localized position error, low-pass filtered,
// with anti-windup (clamped integral, no integration while the output saturates). The output is the
// velocity command fed to the ch.2 algorithm; the step-out guard stays in the planner.
#include <vector>
#include "rotamag/util/types.h"

namespace rotamag {

struct PathWaypoint {
  Vec3 position = Vec3::Zero();  // [m] world
  double speed = 0;              // [m/s] along the segment that ends here (0 = default speed)
};

struct PathFollowerConfig {
  double kp = 1.0;                       // [1/s] proportional gain on position error
  double ki = 0.3;                       // [1/s^2] integral gain
  double max_integral_velocity = 4e-4;   // [m/s] anti-windup clamp on |ki * integral|
  double max_speed = 1e-3;               // [m/s] output saturation
  double default_speed = 2e-4;           // [m/s]
  double tolerance = 30e-6;              // [m] a waypoint counts as reached within this distance
  double max_acceleration = 1e-4;        // [m/s^2] of the reference's velocity
  double lateral_gain = 0.5;             // [1/s] pulls the reference back onto a segment after a corner
  double correction_time_constant = 0.3; // [s] low-pass on the feedback term (localization noise)

  void validate() const;                 // throws std::invalid_argument
};

struct PathFollowerOutput {
  Vec3 velocity = Vec3::Zero();          // velocity command [m/s]
  Vec3 reference = Vec3::Zero();         // reference position [m]
  Vec3 error = Vec3::Zero();             // reference - measured [m]
  Vec3 feedforward = Vec3::Zero();       // reference velocity [m/s]
  size_t segment = 0;                    // index of the waypoint being approached
  bool reference_at_end = false;         // the reference has reached the last waypoint
  bool arrived = false;                  // ... and the device is within tolerance of it
};

class PathFollower {
 public:
  explicit PathFollower(PathFollowerConfig config = {});

  // Starts a path from the device's current position. `tolerance` [m]: the last waypoint counts as reached
  // (output().arrived) when the device is this close to it; 0 = the configured tolerance. Throws
  // std::invalid_argument on a non-finite waypoint or speed, a speed above max_speed, or a negative or
  // non-finite tolerance; nothing changes then.
  void setPath(const std::vector<PathWaypoint>& waypoints, const Vec3& start, double tolerance = 0);
  void clear();
  bool active() const { return active_; }

  // One control step with the latest localized position, dt since the previous step [s].
  const PathFollowerOutput& step(const Vec3& measured, double dt);
  const PathFollowerOutput& output() const { return out_; }
  const PathFollowerConfig& config() const { return cfg_; }

 private:
  PathFollowerConfig cfg_;
  std::vector<PathWaypoint> path_;   // path_[0] = start
  bool active_ = false;
  double tolerance_ = 0;             // of the current path [m]
  size_t segment_ = 1;               // reference travels from path_[segment_-1] to path_[segment_]
  Vec3 ref_ = Vec3::Zero();          // virtual reference position [m]
  Vec3 ref_velocity_ = Vec3::Zero(); // its velocity [m/s]
  Vec3 correction_ = Vec3::Zero();   // filtered feedback term [m/s]
  Vec3 integral_ = Vec3::Zero();     // integral of the error [m s]
  PathFollowerOutput out_;
};

}  // namespace rotamag
