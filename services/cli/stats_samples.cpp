// Fast DDS statistics samples -> per-topic figures (stats_samples.h).
#include "stats_samples.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <numeric>
#include <set>

namespace rotamag::cli {

const std::vector<StatsTopic>& statsTopics() {
  static const std::vector<StatsTopic> topics = {
      {StatsKind::kHistoryLatency, "_fastdds_statistics_history2history_latency",
       "eprosima::fastdds::statistics::WriterReaderData", 32},
      {StatsKind::kPublicationThroughput, "_fastdds_statistics_publication_throughput",
       "eprosima::fastdds::statistics::EntityData", 16},
      {StatsKind::kSubscriptionThroughput, "_fastdds_statistics_subscription_throughput",
       "eprosima::fastdds::statistics::EntityData", 16},
      {StatsKind::kDataCount, "_fastdds_statistics_data_count", "eprosima::fastdds::statistics::EntityCount", 16},
      {StatsKind::kResentDatas, "_fastdds_statistics_resent_datas", "eprosima::fastdds::statistics::EntityCount", 16},
      {StatsKind::kGapCount, "_fastdds_statistics_gap_count", "eprosima::fastdds::statistics::EntityCount", 16},
  };
  return topics;
}

std::string guidFromBytes(const uint8_t* b) {
  char out[64];
  std::snprintf(out, sizeof out, "%02x.%02x.%02x.%02x.%02x.%02x.%02x.%02x.%02x.%02x.%02x.%02x|%02x.%02x.%02x.%02x", b[0],
                b[1], b[2], b[3], b[4], b[5], b[6], b[7], b[8], b[9], b[10], b[11], b[12], b[13], b[14], b[15]);
  return out;
}

namespace {
template <typename T>
T readScalar(const uint8_t* p, bool little_endian) {
  uint8_t b[sizeof(T)];
  std::memcpy(b, p, sizeof(T));
  // This machine is little-endian (x86-64, arm64 in practice); a big-endian payload is reversed.
  if (!little_endian) std::reverse(b, b + sizeof(T));
  T v;
  std::memcpy(&v, b, sizeof(T));
  return v;
}
}  // namespace

std::optional<StatsSample> decodeStatsSample(StatsKind kind, const std::vector<uint8_t>& bytes) {
  // Encapsulation: 0x00 0x00 CDR_BE, 0x00 0x01 CDR_LE (plain XCDR1: the statistics types are final structs).
  if (bytes.size() < 4 || bytes[0] != 0 || bytes[1] > 1) return std::nullopt;
  const bool le = bytes[1] == 1;
  const uint8_t* d = bytes.data() + 4;
  const size_t n = bytes.size() - 4;
  StatsSample s;
  switch (kind) {
    case StatsKind::kHistoryLatency:  // GUID writer, GUID reader, float at 32
      if (n < 36) return std::nullopt;
      s.guid = guidFromBytes(d);
      s.reader_guid = guidFromBytes(d + 16);
      s.value = readScalar<float>(d + 32, le);
      return s;
    case StatsKind::kPublicationThroughput:
    case StatsKind::kSubscriptionThroughput:  // GUID, float at 16
      if (n < 20) return std::nullopt;
      s.guid = guidFromBytes(d);
      s.value = readScalar<float>(d + 16, le);
      return s;
    case StatsKind::kDataCount:
    case StatsKind::kResentDatas:
    case StatsKind::kGapCount:  // GUID, unsigned long long at 16 (8-aligned from the data start)
      if (n < 24) return std::nullopt;
      s.guid = guidFromBytes(d);
      s.value = static_cast<double>(readScalar<uint64_t>(d + 16, le));
      return s;
  }
  return std::nullopt;
}

void StatsAggregator::add(StatsKind kind, const StatsSample& s, double t) {
  auto count = [&](std::map<std::string, Count>& m) {
    Count& c = m[s.guid];
    if (c.n == 0 || t < c.t0) c.t0 = t, c.c0 = s.value;
    if (c.n == 0 || t >= c.t1) c.t1 = t, c.c1 = s.value;
    ++c.n;
  };
  switch (kind) {
    case StatsKind::kHistoryLatency: latency_[s.guid].push_back(s.value); break;
    case StatsKind::kPublicationThroughput: pub_[s.guid].push_back(s.value); break;
    case StatsKind::kSubscriptionThroughput: sub_[s.guid].push_back(s.value); break;
    case StatsKind::kDataCount: count(data_); break;
    case StatsKind::kResentDatas: count(resent_); break;
    case StatsKind::kGapCount: count(gaps_); break;
  }
}

std::vector<TopicStats> StatsAggregator::perTopic(const std::map<std::string, std::string>& topic_of) const {
  auto topicOf = [&](const std::string& guid) {
    const auto it = topic_of.find(guid);
    return it == topic_of.end() ? std::string("?") : it->second;
  };
  std::map<std::string, TopicStats> by;
  std::map<std::string, std::set<std::string>> writers, readers;
  auto at = [&](const std::string& guid) -> TopicStats& {
    TopicStats& t = by[topicOf(guid)];
    t.topic = topicOf(guid);
    return t;
  };
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  };
  for (const auto& [g, v] : pub_) at(g).publication_bytes_per_s += median(v), writers[topicOf(g)].insert(g);
  for (const auto& [g, v] : sub_) at(g).subscription_bytes_per_s += median(v), readers[topicOf(g)].insert(g);
  for (const auto& [g, c] : data_) {
    writers[topicOf(g)].insert(g);
    TopicStats& t = at(g);
    if (c.n >= 2 && c.t1 > c.t0) t.samples_per_s = t.samples_per_s.value_or(0) + (c.c1 - c.c0) / (c.t1 - c.t0);
  }
  for (const auto& [g, c] : resent_) at(g).resent += static_cast<uint64_t>(c.c1 - c.c0);
  for (const auto& [g, c] : gaps_) at(g).gaps += static_cast<uint64_t>(c.c1 - c.c0);
  std::map<std::string, std::vector<double>> lat;
  for (const auto& [g, v] : latency_) {
    writers[topicOf(g)].insert(g);
    auto& l = lat[at(g).topic];
    l.insert(l.end(), v.begin(), v.end());
  }
  for (auto& [name, l] : lat) {
    TopicStats& t = by[name];
    t.latency_reports = l.size();
    t.latency_mean_us = std::accumulate(l.begin(), l.end(), 0.0) / l.size() * 1e-3;
    t.latency_max_us = *std::max_element(l.begin(), l.end()) * 1e-3;
  }
  std::vector<TopicStats> out;
  for (auto& [name, t] : by) {
    t.writers = writers[name].size();
    t.readers = readers[name].size();
    out.push_back(t);
  }
  return out;
}

nlohmann::json statsJson(const std::vector<TopicStats>& topics, double window_s) {
  nlohmann::json j;
  j["window_s"] = window_s;
  j["topics"] = nlohmann::json::array();
  for (const auto& t : topics) {
    nlohmann::json e{{"topic", t.topic},
                     {"writers", t.writers},
                     {"readers", t.readers},
                     {"publication_bytes_per_s", t.publication_bytes_per_s},
                     {"subscription_bytes_per_s", t.subscription_bytes_per_s},
                     {"samples_per_s", t.samples_per_s ? nlohmann::json(*t.samples_per_s) : nlohmann::json()},
                     {"resent", t.resent},
                     {"gaps", t.gaps}};
    if (t.latency_reports > 0)
      e["latency_us"] = {{"mean", t.latency_mean_us}, {"max", t.latency_max_us}, {"reports", t.latency_reports}};
    else
      e["latency_us"] = nullptr;
    j["topics"].push_back(e);
  }
  return j;
}

std::string statsTable(const std::vector<TopicStats>& topics, double window_s) {
  std::string s;
  char line[512];
  std::snprintf(line, sizeof line, "Fast DDS statistics over %.1f s\n%-44s %4s %4s %10s %12s %12s %11s %11s %7s %5s\n",
                window_s, "topic", "wr", "rd", "samples/s", "pub B/s", "sub B/s", "lat mean us", "lat max us",
                "resent", "gaps");
  s += line;
  for (const auto& t : topics) {
    char rate[32] = "-", mean[32] = "-", max[32] = "-";
    if (t.samples_per_s) std::snprintf(rate, sizeof rate, "%.1f", *t.samples_per_s);
    if (t.latency_reports) {
      std::snprintf(mean, sizeof mean, "%.1f", t.latency_mean_us);
      std::snprintf(max, sizeof max, "%.1f", t.latency_max_us);
    }
    std::snprintf(line, sizeof line, "%-44s %4zu %4zu %10s %12.0f %12.0f %11s %11s %7llu %5llu\n", t.topic.c_str(),
                  t.writers, t.readers, rate, t.publication_bytes_per_s, t.subscription_bytes_per_s, mean, max,
                  static_cast<unsigned long long>(t.resent), static_cast<unsigned long long>(t.gaps));
    s += line;
  }
  return s;
}

}  // namespace rotamag::cli
