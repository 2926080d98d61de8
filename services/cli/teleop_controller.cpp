#include "teleop_controller.h"

#include <algorithm>

#include "rotamag/clock/clock.h"

namespace rotamag::teleop {

TeleopController::TeleopController(const TeleopConfig& config, TeleopMapper mapper)
    : config_(config), mapper_(std::move(mapper)) {
  validate(config_);
  period_ns_ = secondsToNs(1.0 / config_.rate_hz);
  input_timeout_ns_ = secondsToNs(config_.input_timeout);
}

void TeleopController::onEvent(const InputEvent& e, int64_t now_ns) {
  mapper_.onEvent(e);
  have_event_ = true;
  last_event_ns_ = now_ns;
}

bool TeleopController::inputFresh(int64_t now_ns) const {
  return input_timeout_ns_ == 0 || (have_event_ && now_ns - last_event_ns_ < input_timeout_ns_);
}

std::optional<Vec3> TeleopController::publish(const Vec3& v, int64_t now_ns) {
  have_published_ = true;
  last_publish_ns_ = now_ns;
  ++published_;
  return v;
}

std::optional<Vec3> TeleopController::poll(int64_t now_ns) {
  const bool active = mapper_.deadman() && inputFresh(now_ns);
  if (!active) {
    if (!streaming_) return std::nullopt;
    // Released or stale: zero at once, past the rate limit; then silence (the planner's lease stops the motion).
    streaming_ = false;
    last_stop_ = mapper_.deadman() ? Stop::kInputTimeout : Stop::kReleased;
    return publish(Vec3::Zero(), now_ns);
  }
  if (have_published_ && now_ns - last_publish_ns_ < period_ns_) return std::nullopt;  // the rate limit
  streaming_ = true;
  return publish(mapper_.velocity(), now_ns);
}

int64_t TeleopController::nextDeadlineNs(int64_t now_ns) const {
  const bool active = mapper_.deadman() && inputFresh(now_ns);
  if (!active) return streaming_ ? now_ns : std::numeric_limits<int64_t>::max();  // idle: the next event decides
  int64_t next = have_published_ ? last_publish_ns_ + period_ns_ : now_ns;
  if (input_timeout_ns_ > 0) next = std::min(next, last_event_ns_ + input_timeout_ns_);
  return next;
}

std::optional<Vec3> TeleopController::shutdown(int64_t now_ns) {
  if (!streaming_) return std::nullopt;
  streaming_ = false;
  last_stop_ = Stop::kShutdown;
  return publish(Vec3::Zero(), now_ns);
}

}  // namespace rotamag::teleop
