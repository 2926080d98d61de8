// rotamag export (export_command.h).
#include "export_command.h"

#include <fstream>
#include <iostream>
#include <map>

#include "export_csv.h"
#include "record_types.h"
#include "rotamag/dds/cdr_decode.h"
#include "rotamag/record/mcap_reader.h"

namespace rotamag::cli {

namespace {
int listTopics(const std::string& file) {
  rotamag::record::McapReader r(file);
  std::map<uint16_t, uint64_t> counts;
  rotamag::record::McapMessage m;
  while (r.next(m)) ++counts[m.channel_id];
  for (const auto& [id, c] : r.channels()) {
    auto t = c.metadata.find(kTypeNameKey);
    std::cout << c.topic << "  " << (t == c.metadata.end() ? "?" : t->second) << "  " << counts[id] << " messages\n";
  }
  for (const auto& md : r.metadata()) {
    auto p = md.metadata.find("path");
    std::cout << "metadata " << md.name << (p == md.metadata.end() ? "" : "  " + p->second) << "\n";
  }
  return 0;
}
}  // namespace

int runExport(const ExportOptions& o) {
  try {
    if (o.list) return listTopics(o.file);
    if (o.topic.empty()) {
      std::cerr << "rotamag export: --topic is required (rotamag export FILE --list names them)" << std::endl;
      return 2;
    }
    // Pass 1: the channel, its type and the columns over every sample (sequences may vary in length).
    rotamag::record::McapReader first(o.file);
    rotamag::record::McapMessage m;
    const rotamag::record::McapChannel* channel = nullptr;
    RecordedType type;
    CsvColumns columns;
    columns.add({{"log_time_ns", ""}, {"publish_time_ns", ""}});
    uint64_t n = 0;
    auto decode = [&](const rotamag::record::McapMessage& msg) {
      try {
        return rotamag::dds::decodeCdr(type.library, type.id, msg.data.data(), msg.data.size());
      } catch (const rotamag::dds::CdrDecodeError& e) {
        throw rotamag::dds::CdrDecodeError("message " + std::to_string(n) + " of '" + o.topic + "': " + e.what());
      }
    };
    while (first.next(m)) {
      if (channel == nullptr) {
        channel = first.channelOf(o.topic);
        if (channel != nullptr) type = recordedTypeFrom(channel->metadata);
      }
      if (channel == nullptr || m.channel_id != channel->id) continue;
      columns.add(flattenSample(decode(m), o.max_elements));
      ++n;
    }
    if (channel == nullptr) channel = first.channelOf(o.topic);
    if (channel == nullptr) {
      std::cerr << "rotamag export: '" << o.file << "' has no topic '" << o.topic << "' (--list names them)" << std::endl;
      return 2;
    }
    if (n == 0) type = recordedTypeFrom(channel->metadata);

    std::ofstream file;
    if (!o.output.empty()) {
      file.open(o.output);
      if (!file) {
        std::cerr << "rotamag export: cannot write '" << o.output << "'" << std::endl;
        return 2;
      }
    }
    std::ostream& out = o.output.empty() ? std::cout : file;
    out << columns.header() << "\n";
    // Pass 2: the rows.
    rotamag::record::McapReader second(o.file);
    const uint16_t id = channel->id;
    n = 0;
    while (second.next(m)) {
      if (m.channel_id != id) continue;
      CsvRow row{{"log_time_ns", std::to_string(m.log_time)}, {"publish_time_ns", std::to_string(m.publish_time)}};
      const CsvRow fields = flattenSample(decode(m), o.max_elements);
      row.insert(row.end(), fields.begin(), fields.end());
      out << columns.line(row) << "\n";
      ++n;
    }
    out.flush();
    if (!out) {
      std::cerr << "rotamag export: write failed" << std::endl;
      return 2;
    }
    std::cerr << "rotamag export: " << n << " samples of '" << o.topic << "'" << std::endl;
    return 0;
  } catch (const rotamag::dds::CdrDecodeError& e) {
    std::cerr << "rotamag export: " << e.what() << std::endl;
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "rotamag export: " << e.what() << std::endl;
    return 2;
  }
}

}  // namespace rotamag::cli
