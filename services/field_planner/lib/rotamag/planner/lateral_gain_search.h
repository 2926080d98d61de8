#pragma once
// Online estimate of the ch.5 law's gain (seed ch.5 sec. "Results": the law's K̂ must stay below the device's
// unknown K = mu0 |m||M| / (8 pi d^3 c), eq 3, or the device steps out). The search raises the law's mean spin
// rate slowly while the device keeps up and backs off when localization shows it has stepped out: a synchronous
// device rolls (or screws) at its calibrated distance per radian times the field's mean rate; a stepped-out one
// at a fraction of it (ch.3 eq 5 for the mean rate above step-out). The search steps out on purpose, by design.
namespace rotamag {

struct LateralSearchConfig {
  double initial_rate = 0.5;    // mean actuator rate to start from [rad/s] (the law's K̂ = rate * I / 2pi)
  double raise_rate = 0.03;     // relative increase per second while synchronous [1/s]
  double backoff = 0.7;         // multiply the rate by this on a detected step-out
  double stepout_ratio = 0.5;   // measured / expected speed below this = stepped out
  double window = 2.0;          // speed is judged over this many seconds of poses [s]
  double settle = 3.0;          // after a change of direction (a back-off), judge only after this [s]

  void validate() const;        // throws std::invalid_argument naming the key
};

class LateralGainSearch {
 public:
  LateralGainSearch() = default;
  LateralGainSearch(const LateralSearchConfig& config, double max_rate);

  // One step: dt [s]; measured and expected device speeds [m/s] along the motion over the last window (expected:
  // for the rate in force). Returns the mean actuator rate to command [rad/s].
  double update(double dt, double measured_speed, double expected_speed);

  double rate() const { return rate_; }
  int stepOuts() const { return step_outs_; }
  double maxRate() const { return max_rate_; }

 private:
  LateralSearchConfig c_;
  double max_rate_ = 0;
  double rate_ = 0;
  double since_change_ = 0;
  int step_outs_ = 0;
};

}  // namespace rotamag
