#pragma once
// The teleop's loop, DDS-free (issue 11): reads the source up to the controller's next deadline, feeds events
// to the controller and hands each command to `send`. `rotamag teleop` runs it on its process clock; tests run it
// on a manual clock over a recorded stream.
#include <cstdint>
#include <functional>

#include "rotamag/clock/clock.h"
#include "teleop_controller.h"
#include "teleop_events.h"

namespace rotamag::teleop {

struct TeleopLoopHooks {
  std::function<void(const Vec3& velocity, int64_t now_ns)> send;                  // required
  std::function<void(const InputEvent& e, int64_t now_ns)> on_event;               // optional (--record)
  std::function<void(bool streaming, TeleopController::Stop why)> on_state;        // optional (logging)
  std::function<bool()> stop_requested;                                           // optional (SIGINT/SIGTERM)
};

enum class TeleopEnd { kStopped, kDuration, kInputGone };

// Runs until `end_ns` on `clock`, a stop request or the source's end; a zero is sent at the end if it was moving.
TeleopEnd runTeleopLoop(InputEventSource& source, TeleopController& ctrl, Clock& clock, int64_t end_ns,
                        const TeleopLoopHooks& hooks);

}  // namespace rotamag::teleop
