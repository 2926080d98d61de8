#pragma once
// `rotamag replay FILE`: a recording published again at its original pace (log times, scaled by --rate), each
// sample's bytes and source time stamp as recorded, on its own domain (replay_rules.h), with the project's QoS
// roles, so the localization or the planner runs against yesterday's experiment. Each writer announces the recorded
// type (name, TypeIdentifier, TypeObject; TypeLookup for nested types: replay_types.h), so DDS tools on the replay
// domain see the types as on the recorded one. docs/recording.md "Replay rules".
#include <optional>
#include <string>
#include <vector>

#include "record_types.h"

namespace rotamag::cli {

struct ReplayOptions {
  std::string file;
  double rate = 1.0;                 // 2 = twice as fast
  std::vector<std::string> topics;   // empty: every recorded topic (less actuation and clock topics)
  bool include_actuation = false;
  std::optional<int> domain;
  double match_wait_s = 2.0;         // before the first sample: time for the services' readers to match
  double linger_s = 1.0;             // after the last: reliable delivery, transient-local state for late joiners
  // What "original pace" means: the recorder's receive times (log time, default), or the samples' own
  // header.stamp_ns — the process clock of the services, model time on a simulated bench, which runs faster or
  // slower than the wall (a planner integrating over its clock then sees the recorded time steps).
  bool pace_by_stamp = false;
};

// The header.stamp_ns of a sample whose type's first member is `header` (rotamag::msg::SampleHeader, first member
// `stamp_ns`, int64), read from the payload's first 8 data bytes; std::nullopt for other types or short payloads.
std::optional<int64_t> headerStamp(const RecordedType& type, const std::vector<uint8_t>& payload);

// Overwrites header.seq (the header's second member, uint64, data bytes 8..15) of such a sample; false (payload
// unchanged) for other types or short payloads.
bool setHeaderSeq(const RecordedType& type, std::vector<uint8_t>& payload, uint64_t seq);

// 0: replayed; 2: bad options or file (an actuation topic named without --include-actuation, a topic not in the
// recording); 1: DDS refused an entity.
int runReplay(const ReplayOptions& options);

}  // namespace rotamag::cli
