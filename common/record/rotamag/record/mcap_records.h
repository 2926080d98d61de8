#pragma once
// The MCAP records rotamag reads and writes, as plain values (MCAP specification, "Records").
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace rotamag::record {

struct McapSchema {
  uint16_t id = 0;         // 0 is reserved: "no schema"
  std::string name;        // e.g. "rotamag::msg::CameraFrame"
  std::string encoding;    // e.g. "omgidl"
  std::string data;        // the schema text (bytes)
};

struct McapChannel {
  uint16_t id = 0;
  uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;  // e.g. "cdr"
  std::map<std::string, std::string> metadata;
};

struct McapMessage {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time = 0;      // [ns since the Unix epoch] when the recorder received it
  uint64_t publish_time = 0;  // [ns] the sample's source time stamp
  std::vector<uint8_t> data;  // the serialized payload exactly as sent
};

struct McapMetadata {
  std::string name;
  std::map<std::string, std::string> metadata;
};

struct McapStatistics {
  uint64_t message_count = 0;
  uint16_t schema_count = 0;
  uint32_t channel_count = 0;
  uint32_t attachment_count = 0;
  uint32_t metadata_count = 0;
  uint32_t chunk_count = 0;
  uint64_t message_start_time = 0;
  uint64_t message_end_time = 0;
  std::map<uint16_t, uint64_t> channel_message_counts;
};

}  // namespace rotamag::record
