#pragma once
// A CoilPort that keeps what it was told: the last command, counts, and (up to a preset capacity, reserved
// up front so recording never allocates in the loop) the history of commands.
#include <cstddef>
#include <cstdint>
#include <vector>
#include "rotamag/drive/coil_port.h"

namespace rotamag::drive {

class RecordingCoilPort : public CoilPort {
 public:
  struct Sample {
    Vec3 currents = Vec3::Zero();
    Vec3 rates = Vec3::Zero();
    bool enabled = false;
    bool zero_call = false;  // written by zero()
  };

  explicit RecordingCoilPort(std::size_t history_capacity = 0);

  void writeCurrents(const Vec3& currents, const Vec3& rates, bool enabled) override;
  void zero() override;
  std::string name() const override { return "recording"; }
  // Measurement playback (tests): once set, the port measures and every read returns these currents (NaN in
  // `currents` = echo the last command), with `out_of_range` as given. Call it before the drive is built: the
  // drive asks canMeasure() once.
  void playMeasurement(const Vec3& currents, uint32_t out_of_range = 0) {
    measuring_ = true;
    measured_ = currents;
    measured_out_of_range_ = out_of_range;
  }
  bool canMeasure() const override { return measuring_; }
  // Streamed output (tests): once set, the port takes schedules (writeSchedule records samples[0] as the command
  // and keeps the schedule). Call it before the drive is built: the drive asks acceptsSchedule() once.
  void takeSchedules() { streaming_ = true; }
  bool acceptsSchedule() const override { return streaming_; }
  void writeSchedule(const OutputSchedule& s, bool enabled) override;
  const OutputSchedule& lastSchedule() const { return schedule_; }
  uint64_t schedules() const { return schedules_; }
  bool readCurrents(Vec3& currents, uint32_t& out_of_range) override;
  uint64_t reads() const { return reads_; }
  // Makes the next `n` reads throw std::runtime_error.
  void failNextRead(int n) { fail_next_read_ = n; }

  const Sample& last() const { return last_; }
  const std::vector<Sample>& history() const { return history_; }
  uint64_t writes() const { return writes_; }
  uint64_t zeros() const { return zeros_; }
  uint64_t dropped() const { return dropped_; }   // samples not kept because the history was full
  void clearHistory() { history_.clear(); }

  // Makes the next `n` write()/zero() calls throw std::runtime_error (device error injection for tests).
  void failNext(int n) { fail_next_ = n; }

 private:
  void record(const Sample& s);

  std::size_t capacity_;
  std::vector<Sample> history_;
  Sample last_;
  uint64_t writes_ = 0;
  uint64_t zeros_ = 0;
  uint64_t dropped_ = 0;
  int fail_next_ = 0;
  bool measuring_ = false;
  Vec3 measured_ = Vec3::Zero();
  uint32_t measured_out_of_range_ = 0;
  uint64_t reads_ = 0;
  int fail_next_read_ = 0;
  bool streaming_ = false;
  OutputSchedule schedule_;
  uint64_t schedules_ = 0;
};

}  // namespace rotamag::drive
