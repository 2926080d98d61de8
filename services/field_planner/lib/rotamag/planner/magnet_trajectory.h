#pragma once
// An open-loop trajectory of the actuator magnet's centre, independent of the device (seed ch.4 sec. IV-A,
// fig.7(b): "the actuator magnet's position follows the predefined trajectory in an open-loop fashion"):
// piecewise linear through waypoints, each segment at its own speed, holding the last point at the end.
#include <vector>

#include "rotamag/util/types.h"

namespace rotamag {

struct TrajectoryWaypoint {
  Vec3 position = Vec3::Zero();  // magnet centre, world [m]
  double speed = 0;              // [m/s] along the segment that ends here (ignored for the first waypoint)
};

class MagnetTrajectory {
 public:
  MagnetTrajectory() = default;
  // Throws std::invalid_argument naming the waypoint: empty, non-finite, or a segment speed <= 0.
  explicit MagnetTrajectory(std::vector<TrajectoryWaypoint> waypoints);

  bool empty() const { return wps_.empty(); }
  // Position t seconds after the start (t < 0: the first waypoint; t >= duration(): the last).
  Vec3 at(double t) const;
  double duration() const { return ends_.empty() ? 0.0 : ends_.back(); }

 private:
  std::vector<TrajectoryWaypoint> wps_;
  std::vector<double> ends_;  // time at which segment i (ending at waypoint i + 1) ends [s]
};

}  // namespace rotamag
