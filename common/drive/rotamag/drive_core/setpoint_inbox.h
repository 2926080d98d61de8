#pragma once
// Setpoints and drive controls in arrival order, from the DDS threads to a drive's loop thread (coil and motor
// drive). Bounded: when full, the oldest setpoint goes (the drive follows the latest intent), never a control.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace rotamag {

template <class Setpoint>
class SetpointInbox {
 public:
  struct Item {
    bool is_control = false;
    Setpoint setpoint;
    bool enable = true;
    std::string reason;
    uint64_t command_id = 0;  // the operator's id for its acknowledgement (0 = none wanted)
  };

  SetpointInbox() { pending_.reserve(kCapacity); }

  void pushSetpoint(const Setpoint& sp) {
    Item it;
    it.setpoint = sp;
    push(std::move(it));
  }

  void pushControl(bool enable, const std::string& reason, uint64_t command_id = 0) {
    Item it;
    it.is_control = true;
    it.enable = enable;
    it.reason = reason;
    it.command_id = command_id;
    push(std::move(it));
  }

  // Swaps the pending items into `out` (cleared first); returns how many were dropped since the last call.
  uint64_t take(std::vector<Item>& out) {
    out.clear();
    std::lock_guard<std::mutex> lock(mutex_);
    out.swap(pending_);
    if (pending_.capacity() < kCapacity) pending_.reserve(kCapacity);
    const uint64_t d = dropped_;
    dropped_ = 0;
    return d;
  }

 private:
  static constexpr std::size_t kCapacity = 256;

  void push(Item&& item) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (pending_.size() >= kCapacity) {
      auto victim = std::find_if(pending_.begin(), pending_.end(), [](const Item& i) { return !i.is_control; });
      pending_.erase(victim == pending_.end() ? pending_.begin() : victim);
      ++dropped_;
    }
    pending_.push_back(std::move(item));
  }

  std::mutex mutex_;
  std::vector<Item> pending_;
  uint64_t dropped_ = 0;
};

}  // namespace rotamag
