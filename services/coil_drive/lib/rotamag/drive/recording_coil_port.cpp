#include "rotamag/drive/recording_coil_port.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rotamag::drive {

RecordingCoilPort::RecordingCoilPort(std::size_t history_capacity) : capacity_(history_capacity) {
  history_.reserve(capacity_);
}

void RecordingCoilPort::record(const Sample& s) {
  if (fail_next_ > 0) {
    --fail_next_;
    throw std::runtime_error("recording port: injected device error");
  }
  last_ = s;
  if (history_.size() < capacity_) {
    history_.push_back(s);
  } else if (capacity_ > 0) {
    ++dropped_;
  }
}

void RecordingCoilPort::writeCurrents(const Vec3& currents, const Vec3& rates, bool enabled) {
  record({currents, rates, enabled, false});
  ++writes_;
}

void RecordingCoilPort::writeSchedule(const OutputSchedule& s, bool enabled) {
  const OutputFrame& f = s.samples[0];
  writeCurrents(Vec3(f.value[0], f.value[1], f.value[2]), Vec3(f.rate[0], f.rate[1], f.rate[2]), enabled);
  schedule_.start = s.start;  // only the samples in use (a benchmark times this port too)
  schedule_.period = s.period;
  schedule_.count = s.count;
  std::copy(s.samples.begin(), s.samples.begin() + s.count, schedule_.samples.begin());
  ++schedules_;
}

void RecordingCoilPort::zero() {
  record({Vec3::Zero(), Vec3::Zero(), false, true});
  ++zeros_;
}

bool RecordingCoilPort::readCurrents(Vec3& currents, uint32_t& out_of_range) {
  if (!measuring_) return false;
  if (fail_next_read_ > 0) {
    --fail_next_read_;
    throw std::runtime_error("recording port: injected read error");
  }
  ++reads_;
  for (int c = 0; c < 3; ++c) currents[c] = std::isnan(measured_[c]) ? last_.currents[c] : measured_[c];
  out_of_range = measured_out_of_range_;
  return true;
}

}  // namespace rotamag::drive
