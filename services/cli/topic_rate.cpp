// Per-writer rate, jitter and gaps over a window (topic_rate.h).
#include "topic_rate.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace rotamag::cli {

std::vector<WriterRate> writerRates(const std::vector<Arrival>& arrivals) {
  std::vector<std::string> order;
  std::map<std::string, std::vector<const Arrival*>> by_writer;
  for (const Arrival& a : arrivals) {
    if (by_writer.count(a.writer) == 0) order.push_back(a.writer);
    by_writer[a.writer].push_back(&a);
  }
  std::vector<WriterRate> out;
  for (const std::string& w : order) {
    const auto& v = by_writer[w];
    WriterRate r;
    r.writer = w;
    r.samples = v.size();
    // By sequence number: the first and last the writer wrote within the window we saw.
    const Arrival* lo = *std::min_element(v.begin(), v.end(), [](auto* a, auto* b) { return a->sequence < b->sequence; });
    const Arrival* hi = *std::max_element(v.begin(), v.end(), [](auto* a, auto* b) { return a->sequence < b->sequence; });
    r.first_sequence = lo->sequence;
    r.last_sequence = hi->sequence;
    std::set<uint64_t> seen;
    for (auto* a : v) seen.insert(a->sequence);
    uint64_t prev = r.first_sequence;
    for (uint64_t s : seen) {
      if (s > prev + 1) {
        r.lost += s - prev - 1;
        ++r.gaps;
      }
      prev = s;
    }
    if (v.size() >= 2) {
      const double source_span = (hi->source_ns - lo->source_ns) * 1e-9;
      if (source_span > 0) r.rate_hz = static_cast<double>(r.last_sequence - r.first_sequence) / source_span;
      const double reception_span = (v.back()->reception_ns - v.front()->reception_ns) * 1e-9;
      if (reception_span > 0) r.received_hz = static_cast<double>(v.size() - 1) / reception_span;
      std::vector<double> d;
      for (size_t i = 1; i < v.size(); ++i) d.push_back((v[i]->reception_ns - v[i - 1]->reception_ns) * 1e-9);
      double mean = 0;
      for (double x : d) mean += x;
      mean /= static_cast<double>(d.size());
      double var = 0;
      for (double x : d) var += (x - mean) * (x - mean);
      r.mean_interval_s = mean;
      r.jitter_s = std::sqrt(var / static_cast<double>(d.size()));
      r.min_interval_s = *std::min_element(d.begin(), d.end());
      r.max_interval_s = *std::max_element(d.begin(), d.end());
    }
    out.push_back(r);
  }
  return out;
}

nlohmann::ordered_json toJson(const WriterRate& r) {
  nlohmann::ordered_json j;
  j["writer"] = r.writer;
  j["samples"] = r.samples;
  j["first_sequence"] = r.first_sequence;
  j["last_sequence"] = r.last_sequence;
  j["lost"] = r.lost;
  j["gaps"] = r.gaps;
  j["rate_hz"] = r.rate_hz;
  j["received_hz"] = r.received_hz;
  j["mean_interval_s"] = r.mean_interval_s;
  j["jitter_s"] = r.jitter_s;
  j["min_interval_s"] = r.min_interval_s;
  j["max_interval_s"] = r.max_interval_s;
  return j;
}

}  // namespace rotamag::cli
