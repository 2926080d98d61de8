// rotamag hz: arrivals of a type-erased reader over a window -> topic_rate.h (topic_hz.h).
#include "topic_hz.h"

#include <condition_variable>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <optional>

#include "dds_introspect.h"
#include "raw_topic_reader.h"
#include "rotamag/dds/node.h"
#include "topic_rate.h"

namespace rotamag::cli {

int runHz(const HzOptions& o) {
  using Clock = std::chrono::steady_clock;
  rotamag::dds::shutdown::install();
  const auto deadline = Clock::now() + std::chrono::milliseconds(static_cast<int64_t>(o.timeout_s * 1000));
  Introspection dds;
  std::string why;
  auto type = dds.waitForTopicType(o.topic, deadline, &why);
  if (!type) {
    std::cerr << "rotamag hz: " << why << " within " << o.timeout_s << " s on domain " << dds.domain() << std::endl;
    return 3;
  }
  std::mutex m;
  std::condition_variable cv;
  std::vector<Arrival> arrivals;
  std::optional<Clock::time_point> window_end;
  const auto window = std::chrono::milliseconds(static_cast<int64_t>(o.window_s * 1000));
  {
    // Volatile: a latched sample delivered on joining would count as an arrival and distort the intervals.
    Introspection::TopicType live = *type;
    live.transient_local = false;
    RawTopicReader reader(dds, o.topic, live, [&](const RawSample&, const eprosima::fastdds::dds::SampleInfo& info) {
      std::lock_guard<std::mutex> l(m);
      if (!window_end) window_end = Clock::now() + window;
      if (Clock::now() > *window_end) return;
      Arrival a;
      a.writer = guidText(info.sample_identity.writer_guid());
      a.sequence = info.sample_identity.sequence_number().to64long();
      a.source_ns = info.source_timestamp.to_ns();
      a.reception_ns = info.reception_timestamp.to_ns();
      arrivals.push_back(a);
      cv.notify_all();
    });
    std::unique_lock<std::mutex> l(m);
    while (!rotamag::dds::shutdown::requested()) {
      const auto now = Clock::now();
      if (!window_end && now >= deadline) break;
      if (window_end && now >= *window_end) break;
      cv.wait_until(l, now + std::chrono::milliseconds(100));
    }
  }  // reader gone: `arrivals` is ours alone
  const auto rates = writerRates(arrivals);
  bool measured = false;
  for (const auto& r : rates) measured = measured || r.samples >= 2;
  if (o.json) {
    nlohmann::ordered_json j;
    j["topic"] = o.topic;
    j["type"] = type->type_name;
    j["window_s"] = o.window_s;
    j["writers"] = nlohmann::ordered_json::array();
    for (const auto& r : rates) j["writers"].push_back(toJson(r));
    std::cout << j.dump(2) << std::endl;
  } else {
    std::printf("%s (%s), window %.2f s, %zu writer(s)\n", o.topic.c_str(), type->type_name.c_str(), o.window_s,
                rates.size());
    for (const auto& r : rates) {
      std::printf("  %s: %.3f Hz by sequence numbers, %.3f Hz received, interval mean %.3f ms jitter %.3f ms "
                  "min %.3f ms max %.3f ms, %zu samples, %llu lost in %llu gap(s) (seq %llu..%llu)\n",
                  r.writer.c_str(), r.rate_hz, r.received_hz, r.mean_interval_s * 1e3, r.jitter_s * 1e3,
                  r.min_interval_s * 1e3, r.max_interval_s * 1e3, r.samples, static_cast<unsigned long long>(r.lost),
                  static_cast<unsigned long long>(r.gaps), static_cast<unsigned long long>(r.first_sequence),
                  static_cast<unsigned long long>(r.last_sequence));
    }
  }
  if (!measured) {
    std::cerr << "rotamag hz: fewer than two samples of '" << o.topic << "' (" << arrivals.size() << " received)"
              << std::endl;
    return 3;
  }
  return 0;
}

}  // namespace rotamag::cli
