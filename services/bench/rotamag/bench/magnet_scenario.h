#pragma once
// The magnet bench's scenario (deploy/scenarios/ch4.yaml, format in docs/bench.md "The magnet bench"): a
// programme of magnet tasks (seed ch.4 sec. III, ch.5), one per segment, each flown for its duration, and the
// table rows measured over windows of them with the bounds they must keep. DDS-free: parsed and unit-tested here,
// flown by rotamag-magnet-scenario.
//
// Positions of a task (its path, the magnet's trajectory) are millimetres relative to the device's position when
// the segment starts, so that the programme reads like the seed's figures wherever the previous row left the
// device; offsets and distances are millimetres too; rates rad/s.
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "rotamag/util/types.h"

namespace rotamag::bench {

class MagnetScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// idl/magnet.idl MagnetPlacement / SpinProfile, value for value.
enum class MagnetPlacementKind { kRelative = 0, kTrajectory = 1, kFixedAxis = 2 };
enum class MagnetSpinProfile { kConstant = 0, kLateralLaw = 1, kLateralSearch = 2 };

struct MagnetWaypointSpec {
  Vec3 offset = Vec3::Zero();  // [m] from the device's position at the segment start
  double speed = 0;            // [m/s] along the leg that ends here (the first: 0 = start there)
};

// One MagnetTask (idl/magnet.idl), relative to the device's start.
struct MagnetTaskSpec {
  MagnetPlacementKind placement = MagnetPlacementKind::kRelative;
  Vec3 field_axis = Vec3::Zero();      // commanded w_h; zero = from the motion
  Vec3 direction = Vec3::Zero();       // the device's motion when no path is given
  std::vector<Vec3> path;              // [m] relative to the device start; absolute = start + each
  Vec3 offset = Vec3::Zero();          // relative: p, the device relative to the magnet [m]
  std::vector<MagnetWaypointSpec> trajectory;
  Vec3 actuator_axis = Vec3::Zero();   // fixed_axis
  double distance = 0;                 // fixed_axis |p| [m]
  double spin_rate = 0;                // [rad/s]
  MagnetSpinProfile profile = MagnetSpinProfile::kConstant;
  bool allow_step_out = false;
};

// What a row needs of the running rig; a row whose needs are not met is skipped with the reason in the table.
struct MagnetRequirement {
  std::string device;                  // device_id whose ground truth must be flowing ("" = the scenario's)
  std::string plant_key;               // a top-level key the plant configuration must have (e.g. lumen)
};

struct MagnetExpect {
  std::optional<double> axis_error_deg;      // max field-axis error at the device vs the commanded w_h
  std::optional<double> perpendicular_deg;   // max |90 deg - angle(field axis at the device, path tangent)|
  std::optional<double> min_speed;           // [m/s] mean speed at least this (the device moved at all)
  std::string speed_vs;                      // another row's name: mean speed within speed_tolerance of it
  double speed_tolerance = 0.3;
  std::string attraction_vs;                 // another row's name: mean attraction <= attraction_ratio x its
  double attraction_ratio = 0.5;
  std::optional<double> end_within;          // [m] the device ended within this of the path's end
  bool any() const {
    return axis_error_deg || perpendicular_deg || min_speed || !speed_vs.empty() || !attraction_vs.empty() || end_within;
  }
};

// A table row: a time window of one segment (segment time, s) and its bounds.
struct MagnetRowSpec {
  std::string name;
  double from = 0, to = 0;             // [s] from the segment's start
  MagnetExpect expect;
};

struct MagnetSegment {
  std::string name;
  std::string figure;                  // the seed figure it reproduces (table column)
  std::string device_id;               // the task's device (default: the scenario's)
  MagnetRequirement requires_;
  MagnetTaskSpec task;
  bool cancel = false;                 // no task: enable = false (the drive retracts), e.g. a pause
  double duration = 0;                 // [s]
  std::vector<MagnetRowSpec> rows;     // empty: not in the table
  double start = 0;                    // [s] scenario time (filled by the loader)
  double end() const { return start + duration; }
};

struct MagnetScenario {
  std::string name, description;
  std::string device_id = "sphere1";
  double match_timeout = 30;           // [s] for planner, drive and plant
  double pose_timeout = 10;            // [s] without a pose of the device from the localization -> relay
  std::vector<MagnetSegment> segments;
  double duration() const { return segments.empty() ? 0.0 : segments.back().end(); }
  int segmentAt(double t) const;       // index of the segment running at t (the last one after the end)
  const MagnetRowSpec* findRow(const std::string& name) const;
};

// No duration scale: a trajectory's timing and a row's window belong together (the detour's legs), and the
// magnet's speeds are the seed's.
// Throws MagnetScenarioError "file:line: key: why" for bad input (unknown keys, missing or wrong values, a
// bound naming a row that does not exist).
MagnetScenario parseMagnetScenario(const std::string& yaml_text, const std::string& origin = "<scenario>");
MagnetScenario loadMagnetScenario(const std::string& path);

}  // namespace rotamag::bench
