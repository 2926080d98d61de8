#pragma once
// The wall-clock stamp of a model instant. Every output of the plant for model time t (coil state, ground truth,
// camera frames) carries stampNs(t): the CLOCK_REALTIME reading when the run started at t0, plus (t - t0), plus
// every lag the real-time pacing gave up (a resync). Paced, this is when the state was due on the wall clock;
// a frame and the ground-truth sample of the same instant therefore carry the same stamp.
#include <cmath>
#include <cstdint>

namespace rotamag::plant {

class ModelClock {
 public:
  // Model time t0 happens at wall time wall_ns (CLOCK_REALTIME, ns).
  void start(int64_t wall_ns, double t0) { epoch_ns_ = wall_ns - toNs(t0); }
  // The pacing dropped lag_ns of lag: model time now runs that much later on the wall clock.
  void slip(int64_t lag_ns) { epoch_ns_ += lag_ns; }
  int64_t stampNs(double t) const { return epoch_ns_ + toNs(t); }
  // The model instant of a stamp (the inverse of stampNs): where a streamed command's schedule starts.
  double modelTime(int64_t stamp_ns) const { return static_cast<double>(stamp_ns - epoch_ns_) * 1e-9; }
  int64_t epochNs() const { return epoch_ns_; }

  static int64_t toNs(double seconds) { return static_cast<int64_t>(std::llround(seconds * 1e9)); }

 private:
  int64_t epoch_ns_ = 0;  // wall time of model time 0 [ns]
};

}  // namespace rotamag::plant
