#pragma once
// A bench scenario (deploy/scenarios/*.yaml, format in docs/bench.md): a list of segments. An open-loop
// segment is a commanded world velocity held for a duration, reached by a ramp from the previous segment's
// last command, and optionally turned at constant speed (the seed's U-turn, ch.2 fig.8). A closed-loop
// segment is one rotamag/device/goal for the field planner's path follower: a waypoint path relative to the
// device's localized position at the segment start, or a hold of that position, or a re-centring: a straight
// path to a point given relative to the device's localized position at the scenario start (the open loop's
// drift would otherwise carry the device out of the cameras' view). SI units in code (s, m,
// m/s, rad); the file gives open-loop velocities in m/s, path waypoints in mm and mm/s, angles in degrees.
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "rotamag/util/types.h"

namespace rotamag::bench {

class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Optional pass/fail bounds on a segment's metrics (the run fails if one is exceeded).
struct SegmentExpectation {
  std::optional<double> speed_error;          // |achieved - commanded| / commanded, fraction
  std::optional<double> direction_error_deg;  // [deg]
  std::optional<double> altitude_drift_um;    // |drift| [um]
  std::optional<double> cross_track_um;       // closed-loop path: max distance from the commanded path [um]
  std::optional<double> hold_error_um;        // closed-loop hold: max |p - goal| [um]
};

// One waypoint of a closed-loop path: offset from the device's position at the segment start, and the speed
// along the leg that ends here.
struct PathPoint {
  Vec3 offset = Vec3::Zero();        // [m]
  double speed = 0;                  // [m/s], > 0
};

struct Turn {
  double to_azimuth = 0;                 // [rad] absolute; 0 -> pi turns counter-clockwise seen from above
  std::optional<double> to_elevation;    // [rad]; unset = keep the start elevation
  double duration = 0;                   // [s] starts when the ramp ends
};

struct Segment {
  std::string name;
  double start = 0;                  // [s] scenario time (filled by the loader)
  double duration = 0;               // [s]
  Vec3 velocity = Vec3::Zero();      // target after the ramp [m/s]
  double ramp = 0;                   // [s] from the previous segment's last command (0 = step)
  int ramp_steps = 0;                // 0 = linear ramp; N = N equal steps, like the seed's operator (fig.6b)
  std::optional<Turn> turn;
  bool report = true;                // list it in the table (if it has a steady part)
  SegmentExpectation expect;
  std::string figure;                // table group: open- and closed-loop rows of one figure side by side

  // Closed loop (no velocity commands; one PositionGoal at the segment start).
  bool closed = false;
  bool hold = false;                 // closed: hold the position at the segment start
  std::vector<PathPoint> path;       // closed, not hold: waypoints relative to the start position
  bool recentre = false;             // closed: path = one point relative to the scenario's start position
  double expected_duration = 0;      // closed path: sum of leg length / leg speed [s] (hold: 0)

  double end() const { return start + duration; }
  // The table's group key: `figure`, else the segment's own name.
  const std::string& group() const { return figure.empty() ? name : figure; }
  // Closed path whose legs all point the same way (it has one commanded direction).
  bool straightPath() const;
  // Unit direction of the first leg of a closed path (zero for a hold).
  Vec3 pathDirection() const;
  // Cruise speed of a closed path: the first leg's [m/s] (0 for a hold).
  double pathSpeed() const { return path.empty() ? 0.0 : path.front().speed; }
  double steadyFrom() const { return start + ramp + (turn ? turn->duration : 0.0); }
};

struct Scenario {
  std::string name;
  std::string description;
  std::string device_id = "swimmer1";
  double rate_hz = 20;               // command rate
  double match_timeout = 30;         // [s] bound on waiting for the planner and the plant
  bool enable_drive = true;          // send rotamag/drive/control enable=true before starting
  double duration_scale = 1;         // applied to every duration, ramp and turn, and to path distances
  double goal_tolerance = 30e-6;     // [m] PositionGoal.tolerance of closed-loop segments
  double pose_timeout = 10;          // [s] closed loop is skipped when no pose has arrived within this
  std::vector<Segment> segments;

  double duration() const { return segments.empty() ? 0.0 : segments.back().end(); }
  bool hasClosedLoop() const;
  // End of the last open-loop segment (where a run whose closed-loop part is skipped stops) [s].
  double openLoopEnd() const;
  // Index of the segment that holds time t (the last one after the end, 0 before the start).
  int segmentAt(double t) const;
  // The commanded velocity at scenario time t [m/s] (zero in closed-loop segments: none is sent).
  Vec3 velocityAt(double t) const;
  // The command at the end of segment i (what the next segment ramps from).
  Vec3 finalVelocity(int i) const;
};

Scenario parseScenario(const std::string& yaml_text, const std::string& origin, double duration_scale = 1.0);
Scenario loadScenario(const std::string& path, double duration_scale = 1.0);

// Unit vector of a direction given by elevation above the horizontal plane and azimuth from +x towards +y.
Vec3 directionFromAngles(double elevation, double azimuth);

}  // namespace rotamag::bench
