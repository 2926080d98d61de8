#pragma once
// Gamepad state -> the operator's velocity (issue 11): each mapped absolute axis' deflection u in [-1, 1] about
// the centre of its range, a dead zone d rescaled so the command starts at zero at its edge,
//   u' = sign(u) (|u| - d) / (1 - d)  for |u| > d,  else 0,
// times speed_scale per world axis, the vector's norm capped at speed_scale (a diagonal is no faster than a
// straight push); zero whenever the dead-man button is up.
#include <array>
#include <functional>

#include "rotamag/util/types.h"
#include "teleop_config.h"
#include "teleop_events.h"

namespace rotamag::teleop {

class TeleopMapper {
 public:
  // `range` gives each mapped axis' range (the device's absinfo); throws std::invalid_argument for an empty range.
  TeleopMapper(const TeleopConfig& config, const std::function<AxisRange(uint16_t)>& range);

  // Returns true when the event changed what is commanded (a mapped axis or the dead-man button).
  bool onEvent(const InputEvent& e);

  bool deadman() const { return deadman_; }
  Vec3 velocity() const;  // [m/s]; zero while the dead-man is up

  // u' above for `value` of an axis with range `r`.
  static double deflection(int32_t value, const AxisRange& r, double dead_zone);

 private:
  TeleopConfig config_;
  std::array<AxisRange, 3> ranges_{};
  std::array<int32_t, 3> values_{};
  bool deadman_ = false;
};

}  // namespace rotamag::teleop
