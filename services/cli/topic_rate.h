#pragma once
// `rotamag hz` statistics over one window of arrivals (DDS-free, unit-tested). The rate is judged on the
// writer's RTPS sequence numbers against the writer's source time stamps, rate = (seq_last - seq_first) /
// (t_last - t_first): a sample lost on the way or a late wake-up of this process changes neither end, so the
// figure is the writer's own rate. Jitter and gaps describe the delivery.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace rotamag::cli {

struct Arrival {
  std::string writer;        // writer GUID
  uint64_t sequence = 0;     // RTPS sequence number of the sample (SampleInfo::sample_identity)
  int64_t source_ns = 0;     // writer's source time stamp
  int64_t reception_ns = 0;  // this reader's reception time stamp
};

struct WriterRate {
  std::string writer;
  size_t samples = 0;
  uint64_t first_sequence = 0, last_sequence = 0;
  uint64_t lost = 0;             // sequence numbers inside [first, last] never received
  uint64_t gaps = 0;             // runs of consecutive lost sequence numbers
  double rate_hz = 0;            // (last - first) / (source span); 0 with fewer than two samples
  double received_hz = 0;        // (samples - 1) / (reception span)
  double mean_interval_s = 0;    // reception intervals
  double jitter_s = 0;           // their standard deviation
  double min_interval_s = 0, max_interval_s = 0;
};

// One entry per writer, in first-arrival order. Arrivals of one writer must come in reception order.
std::vector<WriterRate> writerRates(const std::vector<Arrival>& arrivals);

nlohmann::ordered_json toJson(const WriterRate& r);

}  // namespace rotamag::cli
