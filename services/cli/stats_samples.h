#pragma once
// `rotamag stats`, DDS-free half: the Fast DDS 2.9 statistics samples decoded from their CDR
// (/usr/include/fastdds/statistics/types.idl), and their aggregation per topic over one window. docs/cli.md "stats".
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace rotamag::cli {

// The statistics topics `rotamag stats` reads, and the layout of their samples.
enum class StatsKind { kHistoryLatency, kPublicationThroughput, kSubscriptionThroughput, kDataCount, kResentDatas, kGapCount };
struct StatsTopic {
  StatsKind kind;
  const char* name;   // the Fast DDS topic
  const char* type;   // its type name on the wire
  uint32_t key_size;  // bytes of @Key members at the start of the CDR data (GUIDs, 16 each)
};
const std::vector<StatsTopic>& statsTopics();

// One decoded sample: GUIDs as "xx.xx.(12 bytes)|xx.xx.xx.xx" (as `rotamag topics` prints them), and the value:
// latency [ns] (WriterReaderData.data), throughput [B/s] (EntityData.data), counts (EntityCount.count).
struct StatsSample {
  std::string guid;         // writer (latency: the writer), writer or reader of the entity
  std::string reader_guid;  // latency only
  double value = 0;
};
// Decodes `bytes` (the SerializedPayload: 4-byte encapsulation header, then XCDR1 data, either endianness).
// std::nullopt when the payload is too short or the encapsulation is not plain CDR.
std::optional<StatsSample> decodeStatsSample(StatsKind kind, const std::vector<uint8_t>& bytes);
std::string guidFromBytes(const uint8_t* sixteen);

// Per-topic figures over a window: the median throughput report per entity (Fast DDS 2.9 reports bytes over the time
// since its previous send, so a burst after a scheduling stall gives one huge figure: measured 4.8 MB/s for a
// 5.6 kB/s writer on a loaded machine), latency over every report, and the rates of the cumulative counts (change
// between the first and the last report of each writer over the time between them).
struct TopicStats {
  std::string topic;
  size_t writers = 0, readers = 0;          // entities that reported
  double publication_bytes_per_s = 0;       // median report per writer, summed over writers
  double subscription_bytes_per_s = 0;      // median report per reader, summed over readers
  std::optional<double> samples_per_s;      // DATA sub-messages sent per second, summed over writers (DATA_COUNT)
  size_t latency_reports = 0;
  double latency_mean_us = 0, latency_max_us = 0;
  uint64_t resent = 0;                      // DATA re-sent to repair losses (reliable writers), over the window
  uint64_t gaps = 0;                        // GAPs: samples a reliable writer could no longer deliver
};

class StatsAggregator {
 public:
  // `t` [s]: when the report was made (its source time stamp).
  void add(StatsKind kind, const StatsSample& s, double t);
  // Topics of the entities by GUID (from discovery); entities of unknown topic are reported under "?".
  std::vector<TopicStats> perTopic(const std::map<std::string, std::string>& topic_of) const;

 private:
  struct Count {
    double t0 = 0, t1 = 0;
    double c0 = 0, c1 = 0;
    size_t n = 0;
  };
  std::map<std::string, std::vector<double>> pub_, sub_;  // B/s reports by entity
  std::map<std::string, std::vector<double>> latency_; // ns by writer
  std::map<std::string, Count> data_, resent_, gaps_;  // by writer
};

nlohmann::json statsJson(const std::vector<TopicStats>& topics, double window_s);
std::string statsTable(const std::vector<TopicStats>& topics, double window_s);

}  // namespace rotamag::cli
