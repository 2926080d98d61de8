#include "rotamag/drive_core/schedule_playback.h"

#include <algorithm>
#include <cmath>

namespace rotamag::drive {
namespace {

// One output past the schedule's end by `age` seconds, from the last sample (v, r).
bool safeValue(const SafeMotion& m, double v, double r, double age, double& value, double& rate) {
  switch (m.kind) {
    case SafeMotion::Kind::kRampToZero: {
      if (age >= m.time || v == 0.0) {
        value = 0.0;
        rate = 0.0;
        return true;
      }
      value = v * (1.0 - age / m.time);
      rate = -v / m.time;
      return false;
    }
    case SafeMotion::Kind::kContinueRate:
      value = v + r * age;
      rate = r;
      return r == 0.0;
    case SafeMotion::Kind::kHold:
      value = v;
      rate = 0.0;
      return true;
    case SafeMotion::Kind::kApproach: {
      const double gap = m.target - v;
      const double reach = m.speed * age;
      if (std::abs(gap) <= reach) {
        value = m.target;
        rate = 0.0;
        return true;
      }
      value = v + std::copysign(reach, gap);
      rate = std::copysign(m.speed, gap);
      return false;
    }
  }
  return true;
}

}  // namespace

PlaybackPhase playSchedule(const OutputSchedule& s, const SafeOutputs& safe, double t, OutputFrame& out) {
  const OutputFrame& first = s.samples[0];
  out.count = first.count;
  const double end = s.end();
  if (t > end) {
    const OutputFrame& last = s.samples[s.count - 1];
    const double age = t - end;
    bool all_safe = true;
    for (int i = 0; i < last.count; ++i)
      all_safe &= safeValue(safe.motion[i], last.value[i], last.rate[i], age, out.value[i], out.rate[i]);
    return all_safe ? PlaybackPhase::kSafe : PlaybackPhase::kExpired;
  }
  if (t <= s.start || s.count == 1) {
    out = first;
    return PlaybackPhase::kPlaying;
  }
  // Cubic Hermite on [t_j, t_j + h] with the samples' values p and rates m: C1 across samples, exact at them.
  const double h = s.period;
  const double x = (t - s.start) / h;
  const int j = std::clamp(static_cast<int>(std::floor(x)), 0, s.count - 2);
  const double u = std::clamp(x - j, 0.0, 1.0);
  const OutputFrame& a = s.samples[j];
  const OutputFrame& b = s.samples[j + 1];
  const double u2 = u * u, u3 = u2 * u;
  const double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
  const double d00 = (6 * u2 - 6 * u) / h, d10 = 3 * u2 - 4 * u + 1, d01 = -d00, d11 = 3 * u2 - 2 * u;
  for (int i = 0; i < a.count; ++i) {
    out.value[i] = h00 * a.value[i] + h10 * h * a.rate[i] + h01 * b.value[i] + h11 * h * b.rate[i];
    out.rate[i] = d00 * a.value[i] + d10 * a.rate[i] + d01 * b.value[i] + d11 * b.rate[i];
  }
  return PlaybackPhase::kPlaying;
}

}  // namespace rotamag::drive
