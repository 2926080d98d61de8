#include "rotamag/planner/magnet_trajectory.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace rotamag {

MagnetTrajectory::MagnetTrajectory(std::vector<TrajectoryWaypoint> waypoints) {
  if (waypoints.empty()) throw std::invalid_argument("magnet trajectory: no waypoints");
  double t = 0;
  std::vector<double> ends;
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    const TrajectoryWaypoint& w = waypoints[i];
    const std::string at = "magnet trajectory waypoint " + std::to_string(i);
    if (!w.position.allFinite()) throw std::invalid_argument(at + ": position not finite");
    if (i == 0) continue;
    if (!(std::isfinite(w.speed) && w.speed > 0)) throw std::invalid_argument(at + ": speed must be > 0 m/s");
    t += (w.position - waypoints[i - 1].position).norm() / w.speed;
    ends.push_back(t);
  }
  wps_ = std::move(waypoints);
  ends_ = std::move(ends);
}

Vec3 MagnetTrajectory::at(double t) const {
  if (wps_.empty()) return Vec3::Zero();
  double start = 0;
  for (std::size_t i = 0; i < ends_.size(); ++i) {
    if (t < ends_[i]) {
      const double span = ends_[i] - start;
      const double s = span > 0 ? std::max(0.0, (t - start) / span) : 1.0;
      return wps_[i].position + s * (wps_[i + 1].position - wps_[i].position);
    }
    start = ends_[i];
  }
  return wps_.back().position;
}

}  // namespace rotamag
