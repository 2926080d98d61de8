#pragma once
// The magnet bench's numbers, one table row per scenario row (a window of a segment): how the device moved, how
// the magnet moved, the field axis the magnet made at the device, the spin rate and the mean magnetic force —
// and the row's bounds. Computed from the recording alone (no DDS), so every number is unit-tested.
//
// Field axis at the device (seed ch.4 eq 6 with eq 24): the magnet's world spin axis w_a (magnet state's
// orientation x the holder's spin axis, reversed when the spin rate is negative) maps to
// w_h = unit(H^-1 w_a), H^-1 = (3 p p^T - 2 I)/2 for unit p = unit(device - magnet); its angle to the commanded
// w_h (the planner's status) is the row's axis error.
#include <optional>
#include <string>
#include <vector>

#include "rotamag/bench/magnet_recording.h"
#include "rotamag/bench/magnet_scenario.h"

namespace rotamag::bench {

// The field's rotation axis at `device` made by a magnet at `magnet` spinning at `spin_rate` about `spin_axis`
// (eq 6); zero when not spinning or at the magnet.
Vec3 fieldAxisAtDevice(const Vec3& magnet, const Vec3& spin_axis, double spin_rate, const Vec3& device);
// Angle [deg] between two axes (0..180); NaN if either is zero.
double axisAngleDeg(const Vec3& a, const Vec3& b);
// Unit tangent of the polyline at its point nearest to `p` (the segment the point is on).
Vec3 pathTangentAt(const std::vector<Vec3>& path, const Vec3& p);

struct MagnetRowMetrics {
  std::string name, segment, figure;
  std::string skipped;                 // "" = measured; else why (requirement not met, no samples)
  double from = 0, to = 0;             // [s] scenario time of the window
  std::size_t samples = 0;             // ground-truth samples of the device in the window
  Vec3 device_start = Vec3::Zero(), device_end = Vec3::Zero();
  double device_travel = 0;            // [m] path length (sampled every 0.1 s)
  double mean_speed = 0;               // [m/s] travel / window
  Vec3 mean_velocity = Vec3::Zero();   // [m/s] (end - start) / window
  Vec3 magnet_start = Vec3::Zero(), magnet_end = Vec3::Zero();
  double magnet_travel = 0;            // [m]
  double magnet_min_z = 0, magnet_max_z = 0;
  std::optional<double> axis_error_mean_deg, axis_error_max_deg;  // vs the commanded w_h
  std::optional<double> perpendicular_mean_deg, perpendicular_max_deg;  // |90 - angle(w_h actual, tangent)| (path rows)
  double spin_rate_mean = 0;           // mean |spin rate| of the magnet state [rad/s]
  double spin_rate_commanded = 0;      // mean of the planner's commanded rate [rad/s]
  double force_along = 0;              // mean magnetic force along the motion [N]
  double force_toward = 0;             // mean magnetic force toward the magnet (attraction) [N]
  Vec3 force_mean = Vec3::Zero();      // [N]
  int step_outs = 0;                   // lateral search back-offs (planner status, end of the window)
  std::optional<bool> pass;            // nullopt: no bounds
  std::string failure;                 // what failed ("" if passed)
};

// The device's commanded-motion direction for a row: the task's direction, else its path's overall direction;
// the measured mean velocity when the task gives neither (fields axis only).
Vec3 rowMotionDirection(const MagnetSegment& seg, const Vec3& device_start, const Vec3& mean_velocity);

// Rows of every segment, in scenario order. `skipped[i]` non-empty: segment i was not flown (its rows say why).
// `device_starts[i]`: the device's position the segment's task was made relative to (for path tangents).
std::vector<MagnetRowMetrics> magnetRowMetrics(const MagnetScenario& sc, const MagnetRecording& rec,
                                               const std::vector<std::string>& skipped,
                                               const std::vector<Vec3>& device_starts);

bool allMagnetRowsPassed(const std::vector<MagnetRowMetrics>& rows);

}  // namespace rotamag::bench
