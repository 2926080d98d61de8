// rotamag echo: raw samples -> CDR decoder -> JSON / YAML (topic_echo.h).
#include "topic_echo.h"

#include <condition_variable>
#include <deque>
#include <iostream>
#include <mutex>

#include "dds_introspect.h"
#include "raw_topic_reader.h"
#include "rotamag/dds/cdr_decode.h"
#include "rotamag/dds/node.h"
#include "yaml_from_json.h"

namespace rotamag::cli {

int runEcho(const EchoOptions& o) {
  rotamag::dds::shutdown::install();
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(static_cast<int64_t>(o.timeout_s * 1000));
  Introspection dds;
  std::string why;
  auto type = dds.waitForTopicType(o.topic, deadline, &why);
  if (!type) {
    std::cerr << "rotamag echo: " << why << " within " << o.timeout_s << " s on domain " << dds.domain() << std::endl;
    return 3;
  }
  const rotamag::dds::TypeLibrary library = dds.library();  // complete for this type: decode from a stable copy

  std::mutex m;
  std::condition_variable cv;
  std::deque<RawSample> queue;
  // Printing a large sample (a camera frame is ~1 MB of JSON) can be slower than the topic: keep the newest.
  constexpr size_t kQueueBound = 64;
  size_t dropped = 0;
  RawTopicReader reader(dds, o.topic, *type, [&](const RawSample& s, const auto&) {
    std::lock_guard<std::mutex> l(m);
    if (queue.size() >= kQueueBound) {
      queue.pop_front();
      ++dropped;
    }
    queue.push_back(s);
    cv.notify_all();
  });

  int printed = 0;
  std::unique_lock<std::mutex> l(m);
  while (o.count == 0 || printed < o.count) {
    if (std::chrono::steady_clock::now() >= deadline || rotamag::dds::shutdown::requested()) break;
    if (queue.empty()) {
      cv.wait_until(l, std::min(deadline, std::chrono::steady_clock::now() + std::chrono::milliseconds(100)));
      continue;
    }
    RawSample s = std::move(queue.front());
    queue.pop_front();
    l.unlock();
    try {
      const nlohmann::ordered_json j = rotamag::dds::decodeCdr(library, type->id, s.bytes.data(), s.bytes.size());
      if (o.yaml) {
        std::cout << "---\n" << yamlFromJson(j) << "\n";
      } else {
        std::cout << (o.pretty ? j.dump(2) : j.dump()) << "\n";
      }
      std::cout.flush();
    } catch (const rotamag::dds::CdrDecodeError& e) {
      std::cerr << "rotamag echo: a sample of '" << o.topic << "' (" << type->type_name << ") did not decode: "
                << e.what() << std::endl;
      return 2;
    }
    ++printed;
    l.lock();
  }
  if (dropped > 0) {
    std::cerr << "rotamag echo: " << dropped << " sample(s) of '" << o.topic << "' not printed (output slower than "
              << "the topic)" << std::endl;
  }
  if (printed == 0 || (o.count > 0 && printed < o.count)) {
    std::cerr << "rotamag echo: " << printed << " sample(s) of '" << o.topic << "' within " << o.timeout_s << " s"
              << std::endl;
    return 3;
  }
  return 0;
}

}  // namespace rotamag::cli
