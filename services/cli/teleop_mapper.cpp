#include "teleop_mapper.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <linux/input-event-codes.h>

namespace rotamag::teleop {

TeleopMapper::TeleopMapper(const TeleopConfig& config, const std::function<AxisRange(uint16_t)>& range)
    : config_(config) {
  validate(config_);
  for (int i = 0; i < 3; ++i) {
    const AxisMapping& m = config_.axes[i];
    if (!m.mapped) continue;
    ranges_[i] = range(m.code);
    if (ranges_[i].maximum <= ranges_[i].minimum)
      throw std::invalid_argument("teleop: axis " + m.name + " has an empty range [" +
                                  std::to_string(ranges_[i].minimum) + ", " + std::to_string(ranges_[i].maximum) + "]");
    // At rest until the device reports: the centre.
    values_[i] = static_cast<int32_t>((static_cast<int64_t>(ranges_[i].minimum) + ranges_[i].maximum) / 2);
  }
}

bool TeleopMapper::onEvent(const InputEvent& e) {
  if (e.type == EV_KEY && e.code == config_.deadman_code) {
    const bool held = e.value != 0;  // 1 press, 2 autorepeat, 0 release
    const bool changed = held != deadman_;
    deadman_ = held;
    return changed;
  }
  if (e.type != EV_ABS) return false;
  bool changed = false;
  for (int i = 0; i < 3; ++i) {
    if (!config_.axes[i].mapped || config_.axes[i].code != e.code) continue;
    changed = changed || values_[i] != e.value;
    values_[i] = e.value;
  }
  return changed;
}

double TeleopMapper::deflection(int32_t value, const AxisRange& r, double dead_zone) {
  const double centre = 0.5 * (static_cast<double>(r.minimum) + r.maximum);
  const double half = 0.5 * (static_cast<double>(r.maximum) - r.minimum);
  const double u = std::clamp((value - centre) / half, -1.0, 1.0);
  if (std::abs(u) <= dead_zone) return 0;
  return std::copysign((std::abs(u) - dead_zone) / (1 - dead_zone), u);
}

Vec3 TeleopMapper::velocity() const {
  Vec3 v = Vec3::Zero();
  if (!deadman_) return v;
  for (int i = 0; i < 3; ++i) {
    const AxisMapping& m = config_.axes[i];
    if (!m.mapped) continue;
    const double u = deflection(values_[i], ranges_[i], config_.dead_zone);
    v[i] = (m.invert ? -u : u) * config_.speed_scale;
  }
  const double n = v.norm();
  if (n > config_.speed_scale) v *= config_.speed_scale / n;
  return v;
}

}  // namespace rotamag::teleop
