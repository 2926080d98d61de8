#pragma once
// The mean velocity of a position record: the least-squares slope of position against time. Two passes about
// the means, so epoch-sized time stamps stay well conditioned and a straight line is recovered exactly.
#include <optional>

#include "rotamag/util/types.h"

namespace rotamag {

// Over [first, last): time_of(sample) -> time [s], position_of(sample) -> Vec3 [m]. nullopt with fewer than
// `min_samples` samples or when they all share one time.
template <class It, class TimeOf, class PositionOf>
std::optional<Vec3> leastSquaresVelocity(It first, It last, TimeOf time_of, PositionOf position_of,
                                         int min_samples = 3) {
  int n = 0;
  double t_mean = 0;
  Vec3 p_mean = Vec3::Zero();
  for (It it = first; it != last; ++it) {
    ++n;
    t_mean += time_of(*it);
    p_mean += position_of(*it);
  }
  if (n < min_samples || n < 2) return std::nullopt;
  t_mean /= n;
  p_mean /= n;
  double stt = 0;
  Vec3 stp = Vec3::Zero();
  for (It it = first; it != last; ++it) {
    const double dt = time_of(*it) - t_mean;
    stt += dt * dt;
    stp += dt * (position_of(*it) - p_mean);
  }
  if (!(stt > 0)) return std::nullopt;
  return Vec3(stp / stt);
}

}  // namespace rotamag
