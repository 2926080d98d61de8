#pragma once
// A small MCAP writer (docs/recording.md, docs/decisions.md "Recording: our own MCAP writer"): header, schema and
// channel records and metadata in the data section, messages in uncompressed chunks each followed by its message
// index records, then Data End (data section CRC32), the summary section (schemas, channels, statistics, chunk
// and metadata indexes), summary offsets and the footer (summary CRC32). Standard MCAP tools (Foxglove, the
// `mcap` CLI, @mcap/core) read such a file indexed or streamed. Not thread-safe: one writer per file, the
// caller serializes. Throws std::runtime_error (path and errno) when the file cannot be written.
#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "rotamag/record/mcap_bytes.h"
#include "rotamag/record/mcap_records.h"

namespace rotamag::record {

struct McapWriterOptions {
  std::string profile;                   // Header.profile ("" = none of the well-known profiles)
  std::string library = "rotamag";       // Header.library: who wrote the file
  uint64_t chunk_size = 4u << 20;        // a chunk is closed once its records reach this many bytes
};

class McapWriter {
 public:
  McapWriter(const std::string& path, McapWriterOptions options = {});
  ~McapWriter();  // close(), errors only logged to stderr
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // Ids are assigned from 1. The records go into the data section at once (before any message that uses
  // them) and again into the summary.
  uint16_t addSchema(const std::string& name, const std::string& encoding, const std::string& data);
  uint16_t addChannel(uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                      const std::map<std::string, std::string>& metadata);
  void addMetadata(const std::string& name, const std::map<std::string, std::string>& metadata);

  // Throws std::invalid_argument for a channel id never added.
  void write(uint16_t channel_id, uint32_t sequence, uint64_t log_time, uint64_t publish_time, const uint8_t* data,
             size_t size);

  // Flushes the open chunk, writes the summary and footer, closes the file. Idempotent.
  void close();

  const McapStatistics& statistics() const { return stats_; }
  uint64_t bytesWritten() const { return offset_; }

 private:
  void emit(const uint8_t* data, size_t n);           // to the file, counted in offset_ and the CRCs
  void emitRecord(uint8_t opcode, const Bytes& content);
  void flushChunk();

  std::string path_;
  McapWriterOptions options_;
  std::FILE* file_ = nullptr;
  std::vector<char> file_buffer_;
  uint64_t offset_ = 0;
  uint32_t data_crc_ = 0;           // running CRC32 of the data section (file start to Data End)
  bool in_summary_ = false;
  uint32_t summary_crc_ = 0;        // running CRC32 from the summary start
  McapStatistics stats_;
  std::vector<McapSchema> schemas_;
  std::vector<McapChannel> channels_;
  struct MetadataIndex {
    uint64_t offset, length;
    std::string name;
  };
  std::vector<MetadataIndex> metadata_index_;
  // The open chunk: its records, time range, and per channel the (log_time, offset in records) of each message.
  Bytes chunk_;
  uint64_t chunk_start_time_ = 0, chunk_end_time_ = 0;
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> chunk_index_entries_;
  Bytes chunk_indexes_;             // the Chunk Index records for the summary, serialized as they come
};

}  // namespace rotamag::record
