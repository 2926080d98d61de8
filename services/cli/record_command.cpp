// rotamag record: discovery -> type-erased readers -> MCAP (record_command.h).
#include "record_command.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>

#include "dds_introspect.h"
#include "raw_topic_reader.h"
#include "record_types.h"
#include "rotamag/dds/node.h"
#include "rotamag/record/idl_schema.h"
#include "rotamag/record/mcap_writer.h"

#ifndef ROTAMAG_VERSION
#define ROTAMAG_VERSION "unknown"
#endif

namespace rotamag::cli {

namespace fs = std::filesystem;

namespace {

uint64_t realtimeNs() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<uint64_t>(ts.tv_sec) * 1'000'000'000ull + static_cast<uint64_t>(ts.tv_nsec);
}

std::string isoTime(uint64_t ns) {
  const std::time_t s = static_cast<std::time_t>(ns / 1'000'000'000ull);
  std::tm tm{};
  gmtime_r(&s, &tm);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return b;
}

// The regular files a --config / --calibration argument names (a folder: its files, sorted, not recursive).
std::vector<fs::path> filesOf(const std::string& arg, const char* option) {
  const fs::path p(arg);
  if (fs::is_regular_file(p)) return {p};
  if (!fs::is_directory(p)) throw std::invalid_argument(std::string(option) + " '" + arg + "': no such file or folder");
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(p))
    if (e.is_regular_file()) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  if (!f) throw std::invalid_argument("cannot read '" + p.string() + "'");
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

struct TopicRecord {
  uint16_t channel = 0;
  uint64_t messages = 0;
  uint64_t bytes = 0;
  uint64_t lost = 0;
  std::map<std::string, int64_t> last_seq;  // per writer GUID
  std::unique_ptr<RawTopicReader> reader;
};

}  // namespace

int runRecord(const RecordOptions& o) {
  rotamag::dds::shutdown::install();
  // Metadata first: a bad path changes nothing (no file is created).
  std::vector<std::pair<std::string, std::map<std::string, std::string>>> metadata;
  try {
    for (const auto& [args, name, option] : {std::tuple{&o.configs, "config", "--config"},
                                             std::tuple{&o.calibrations, "calibration", "--calibration"}}) {
      for (const auto& a : *args)
        for (const auto& f : filesOf(a, option))
          metadata.push_back({name, {{"path", fs::absolute(f).string()}, {"content", slurp(f)}}});
    }
  } catch (const std::exception& e) {
    std::cerr << "rotamag record: " << e.what() << std::endl;
    return 2;
  }

  Introspection dds;
  rotamag::record::McapWriterOptions wo;
  wo.library = std::string("rotamag ") + ROTAMAG_VERSION;
  std::unique_ptr<rotamag::record::McapWriter> writer;
  try {
    writer = std::make_unique<rotamag::record::McapWriter>(o.output, wo);
    char host[256] = {0};
    gethostname(host, sizeof host - 1);
    const uint64_t now = realtimeNs();
    writer->addMetadata("rotamag", {{"version", ROTAMAG_VERSION},
                                    {"domain", std::to_string(dds.domain())},
                                    {"host", host},
                                    {"started", isoTime(now)},
                                    {"started_ns", std::to_string(now)},
                                    {"participant_profile", rotamag::dds::participantProfile()},
                                    {"command", o.command_line}});
    for (const auto& [name, md] : metadata) writer->addMetadata(name, md);
  } catch (const std::exception& e) {
    std::cerr << "rotamag record: " << e.what() << std::endl;
    return 1;
  }

  std::mutex m;  // guards writer and topics (samples arrive on Fast DDS threads)
  std::map<std::string, TopicRecord> topics;
  std::set<std::string> given(o.topics.begin(), o.topics.end());
  std::map<std::string, std::chrono::steady_clock::time_point> retry_after;  // topics whose type was not learnt yet
  std::string write_error;

  auto wanted = [&](const std::string& topic) {
    return given.empty() ? topic.rfind("rotamag/", 0) == 0 : given.count(topic) > 0;
  };
  const auto start = std::chrono::steady_clock::now();
  const auto end = start + std::chrono::milliseconds(static_cast<int64_t>(o.duration_s * 1000));
  std::cerr << "rotamag record: domain " << dds.domain() << " -> " << o.output << (o.duration_s > 0 ? "" : " (Ctrl-C to stop)")
            << std::endl;
  while (!rotamag::dds::shutdown::requested() && (o.duration_s <= 0 || std::chrono::steady_clock::now() < end)) {
    std::set<std::string> candidates;
    for (const auto& e : dds.endpoints())
      if (e.writer && wanted(e.topic)) candidates.insert(e.topic);
    for (const auto& topic : candidates) {
      {
        std::lock_guard<std::mutex> l(m);
        if (topics.count(topic)) continue;
      }
      // (topics gains entries only on this thread; the lock is for the callbacks' counters)
      auto ra = retry_after.find(topic);
      if (ra != retry_after.end() && std::chrono::steady_clock::now() < ra->second) continue;
      std::string why;
      auto type = dds.waitForTopicType(topic, std::chrono::steady_clock::now() + std::chrono::milliseconds(
                                                  static_cast<int64_t>(o.type_timeout_s * 1000)), &why);
      if (!type) {
        std::cerr << "rotamag record: '" << topic << "' not recorded yet: " << why << std::endl;
        retry_after[topic] = std::chrono::steady_clock::now() + std::chrono::seconds(2);
        continue;
      }
      const rotamag::dds::TypeLibrary library = dds.library();
      // The channel under the lock; the DataReader outside it: creating one waits for Fast DDS locks that a
      // listener thread holds while its callback waits for `m`.
      TopicRecord* recp = nullptr;
      uint16_t channel = 0;
      try {
        std::lock_guard<std::mutex> l(m);
        const auto schema_text = rotamag::record::omgidlSchema(type->type_name);
        uint16_t schema_id = 0;
        if (schema_text) {
          schema_id = writer->addSchema(type->type_name, "omgidl", *schema_text);
        } else {
          std::cerr << "rotamag record: type '" << type->type_name << "' of '" << topic
                    << "' is not in rotamag's IDL: channel without schema" << std::endl;
        }
        channel = writer->addChannel(schema_id, topic, "cdr",
                                     recordedTypeMetadata(type->type_name, type->id, library, type->reliable,
                                                          type->transient_local));
        recp = &topics[topic];
        recp->channel = channel;
      } catch (const std::exception& e) {
        std::cerr << "rotamag record: cannot record '" << topic << "': " << e.what() << std::endl;
        retry_after[topic] = std::chrono::steady_clock::time_point::max();
        continue;
      }
      auto reader = std::make_unique<RawTopicReader>(dds, topic, *type, [&, channel, recp](const RawSample& s, const auto& info) {
        const int64_t reception = info.reception_timestamp.to_ns();
        const uint64_t log_time = reception > 0 ? static_cast<uint64_t>(reception) : realtimeNs();
        const uint64_t publish_time = static_cast<uint64_t>(std::max<int64_t>(0, info.source_timestamp.to_ns()));
        const int64_t seq = info.sample_identity.sequence_number().to64long();
        std::lock_guard<std::mutex> lock(m);
        if (!writer) return;
        int64_t& last = recp->last_seq[guidText(info.sample_identity.writer_guid())];
        if (last > 0 && seq > last + 1) recp->lost += static_cast<uint64_t>(seq - last - 1);
        last = std::max(last, seq);
        try {
          writer->write(channel, static_cast<uint32_t>(seq), log_time, publish_time, s.bytes.data(), s.bytes.size());
        } catch (const std::exception& e) {
          if (write_error.empty()) write_error = e.what();
          return;
        }
        ++recp->messages;
        recp->bytes += s.bytes.size();
      });
      {
        std::lock_guard<std::mutex> l(m);
        recp->reader = std::move(reader);
      }
      std::cerr << "rotamag record: recording '" << topic << "' (" << type->type_name << ")" << std::endl;
    }
    {
      std::lock_guard<std::mutex> l(m);
      if (!write_error.empty()) break;
    }
    rotamag::dds::shutdown::waitFor(std::chrono::milliseconds(200));
  }

  // Readers first (no callback after this; not under `m`, see above), then the file.
  std::vector<std::unique_ptr<RawTopicReader>> readers;
  {
    std::lock_guard<std::mutex> l(m);
    for (auto& [topic, rec] : topics) readers.push_back(std::move(rec.reader));
  }
  readers.clear();
  std::lock_guard<std::mutex> l(m);
  int rc = 0;
  try {
    writer->close();
  } catch (const std::exception& e) {
    if (write_error.empty()) write_error = e.what();
  }
  if (!write_error.empty()) {
    std::cerr << "rotamag record: " << write_error << std::endl;
    rc = 1;
  }
  uint64_t total = 0, lost = 0;
  for (const auto& [topic, rec] : topics) {
    std::cout << "recorded " << topic << ": " << rec.messages << " messages, " << rec.bytes << " bytes, " << rec.lost
              << " lost" << std::endl;
    total += rec.messages;
    lost += rec.lost;
  }
  std::cout << "recorded " << total << " messages on " << topics.size() << " topics into " << o.output << " ("
            << writer->bytesWritten() << " bytes), " << lost << " lost" << std::endl;
  writer.reset();
  return rc;
}

}  // namespace rotamag::cli
