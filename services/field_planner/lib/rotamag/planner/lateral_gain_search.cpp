#include "rotamag/planner/lateral_gain_search.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace rotamag {

void LateralSearchConfig::validate() const {
  auto pos = [](double v, const char* key) {
    if (!(std::isfinite(v) && v > 0)) throw std::invalid_argument(std::string("lateral_search.") + key + " must be > 0");
  };
  pos(initial_rate, "initial_rate");
  pos(raise_rate, "raise_rate");
  pos(window, "window");
  pos(settle, "settle");
  if (!(backoff > 0 && backoff < 1)) throw std::invalid_argument("lateral_search.backoff must be in (0, 1)");
  if (!(stepout_ratio > 0 && stepout_ratio < 1))
    throw std::invalid_argument("lateral_search.stepout_ratio must be in (0, 1)");
}

LateralGainSearch::LateralGainSearch(const LateralSearchConfig& config, double max_rate)
    : c_(config), max_rate_(max_rate), rate_(std::min(config.initial_rate, max_rate)) {
  c_.validate();
  if (!(max_rate > 0)) throw std::invalid_argument("lateral search: max rate must be > 0");
}

double LateralGainSearch::update(double dt, double measured_speed, double expected_speed) {
  since_change_ += dt;
  // Judge only once the speed window holds poses taken entirely at the present rate's regime.
  if (since_change_ >= std::max(c_.settle, c_.window) && expected_speed > 0 &&
      measured_speed < c_.stepout_ratio * expected_speed) {
    rate_ *= c_.backoff;
    since_change_ = 0;
    ++step_outs_;
    return rate_;
  }
  if (since_change_ >= c_.settle) rate_ = std::min(max_rate_, rate_ * (1.0 + c_.raise_rate * dt));
  return rate_;
}

}  // namespace rotamag
