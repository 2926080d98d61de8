#pragma once
// When `rotamag teleop` publishes (issue 11, docs/cli.md "Teleop"), DDS-free, on the teleop's clock:
//   - dead-man held and input fresh: the mapped velocity, at most rate_hz commands per second, at least one per
//     1/rate_hz (each renews the command's lease, TeleopConfig::command_timeout, in the planner);
//   - dead-man released, or no input event for input_timeout (a frozen or unplugged device): a zero velocity at
//     once, past the rate limit, then silence: the lease runs out and the planner stops as on a cancel;
//   - shutdown (SIGINT/SIGTERM): zero at once if it was moving. A killed teleop leaves the planner's lease to stop.
#include <cstdint>
#include <limits>
#include <optional>

#include "rotamag/util/types.h"
#include "teleop_config.h"
#include "teleop_mapper.h"

namespace rotamag::teleop {

class TeleopController {
 public:
  enum class Stop { kNone, kReleased, kInputTimeout, kShutdown };

  TeleopController(const TeleopConfig& config, TeleopMapper mapper);

  void onEvent(const InputEvent& e, int64_t now_ns);
  // The command to publish at `now_ns`, if any. Call after each event and whenever nextDeadlineNs() is reached.
  std::optional<Vec3> poll(int64_t now_ns);
  // When poll() may have something to publish next without a new event (max() when idle).
  int64_t nextDeadlineNs(int64_t now_ns) const;
  // Shutdown: zero if it was streaming, else nothing.
  std::optional<Vec3> shutdown(int64_t now_ns);

  bool streaming() const { return streaming_; }
  Stop lastStop() const { return last_stop_; }  // why the latest stream ended
  uint64_t published() const { return published_; }
  const TeleopMapper& mapper() const { return mapper_; }

 private:
  std::optional<Vec3> publish(const Vec3& v, int64_t now_ns);
  bool inputFresh(int64_t now_ns) const;

  TeleopConfig config_;
  TeleopMapper mapper_;
  int64_t period_ns_ = 0;
  int64_t input_timeout_ns_ = 0;   // 0 = never
  bool have_event_ = false;
  int64_t last_event_ns_ = 0;
  bool streaming_ = false;
  bool have_published_ = false;
  int64_t last_publish_ns_ = 0;
  Stop last_stop_ = Stop::kNone;
  uint64_t published_ = 0;
};

}  // namespace rotamag::teleop
