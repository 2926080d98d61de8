#pragma once
// Stale and duplicate samples on the command and setpoint topics (issue 12 "Bad input", docs/reliability.md
// "Storm"). header.seq counts from 1 per writer (Writer::write) and DDS hands a reader one writer's samples in
// order, once; so a sample whose seq is 0, or not above the last seq seen from the same writer, was not written by
// Writer::write in that order: a duplicate, or an old sample re-published with its old header. It must change
// nothing. Readers of commands and setpoints ask fresh() first, before any check of the content, and count what
// it refuses on health as `stale_seq:<topic>`.
#include <cstdint>
#include <map>
#include <mutex>
#include <string>

#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "rotamag/dds/node.h"

namespace rotamag::dds {

class SequenceGuard {
 public:
  SequenceGuard(Node& node, const std::string& topic) : node_(node), counter_("stale_seq:" + topic) {}

  // True if `seq` is above every seq seen from the sample's writer (it is then remembered, whatever the content
  // turns out to be); otherwise counts the sample on health and returns false.
  bool fresh(const eprosima::fastdds::dds::SampleInfo& info, uint64_t seq) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const auto writer = info.sample_identity.writer_guid();
      auto it = last_.find(writer);
      if (seq != 0 && (it == last_.end() || seq > it->second)) {
        // Bounded: a storm of short-lived writers must not grow the map without end (one entry goes; that writer's next sample then counts as its first).
        if (it == last_.end() && last_.size() >= kMaxWriters) last_.erase(last_.begin());
        last_[writer] = seq;
        return true;
      }
    }
    node_.count(counter_);
    return false;
  }

 private:
  static constexpr std::size_t kMaxWriters = 1024;
  Node& node_;
  const std::string counter_;
  std::mutex mutex_;
  std::map<eprosima::fastrtps::rtps::GUID_t, uint64_t> last_;
};

}  // namespace rotamag::dds
