#include "teleop_loop.h"

#include <algorithm>

namespace rotamag::teleop {

TeleopEnd runTeleopLoop(InputEventSource& source, TeleopController& ctrl, Clock& clock, int64_t end_ns,
                        const TeleopLoopHooks& hooks) {
  constexpr int64_t kPollNs = 100'000'000;  // stop requests and the end are seen within 100 ms
  TeleopEnd how = TeleopEnd::kStopped;
  bool was_streaming = false;
  auto stateChanged = [&] {
    if (ctrl.streaming() == was_streaming) return;
    was_streaming = ctrl.streaming();
    if (hooks.on_state) hooks.on_state(was_streaming, ctrl.lastStop());
  };
  while (!(hooks.stop_requested && hooks.stop_requested())) {
    const int64_t now0 = clock.nowNs();
    if (now0 >= end_ns) {
      how = TeleopEnd::kDuration;
      break;
    }
    const int64_t deadline = std::min({ctrl.nextDeadlineNs(now0), now0 + kPollNs, end_ns});
    InputEvent ev;
    const InputEventSource::Status st = source.next(deadline, ev);
    const int64_t now = clock.nowNs();
    if (st == InputEventSource::Status::kEnd) {
      how = TeleopEnd::kInputGone;
      break;
    }
    if (st == InputEventSource::Status::kEvent) {
      ctrl.onEvent(ev, now);
      if (hooks.on_event) hooks.on_event(ev, now);
    }
    if (now >= end_ns) {  // the end's zero (below) is the last command, not one more velocity at the same instant
      how = TeleopEnd::kDuration;
      break;
    }
    if (auto v = ctrl.poll(now)) hooks.send(*v, now);
    stateChanged();
  }
  const int64_t now = clock.nowNs();
  if (auto v = ctrl.shutdown(now)) hooks.send(*v, now);
  stateChanged();
  return how;
}

}  // namespace rotamag::teleop
