#pragma once
// A streaming MCAP reader for the files McapWriter writes and for other writers' uncompressed files: reads the
// data section front to back (chunked or not), keeps the schema, channel and metadata records it meets, hands out
// messages in file order, checks every CRC that is not 0 (chunks, data section, summary), and after Data End
// reads the summary's statistics and the footer. Compressed chunks (lz4, zstd) are refused with McapFormatError.
#include <cstdint>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "rotamag/record/mcap_bytes.h"
#include "rotamag/record/mcap_records.h"

namespace rotamag::record {

class McapReader {
 public:
  // Opens the file and reads magic and header; throws std::runtime_error (cannot open) or McapFormatError.
  explicit McapReader(const std::string& path);

  // The next message in file order; false once the data section has ended (summary and footer then read and
  // checked). Schemas, channels and metadata seen so far are available at every point.
  bool next(McapMessage& out);
  // Reads to the end (messages discarded): all schemas, channels, metadata and the statistics.
  void skipToEnd();

  const std::string& profile() const { return profile_; }
  const std::string& library() const { return library_; }
  const std::map<uint16_t, McapSchema>& schemas() const { return schemas_; }
  const std::map<uint16_t, McapChannel>& channels() const { return channels_; }
  const std::vector<McapMetadata>& metadata() const { return metadata_; }
  // The summary's Statistics record, once next() has returned false (if the file has one).
  const std::optional<McapStatistics>& statistics() const { return statistics_; }
  // The channel of `topic`, or nullptr.
  const McapChannel* channelOf(const std::string& topic) const;

 private:
  // One top-level record: false at end of file. Content into `content`; CRCs updated.
  bool readRecord(uint8_t& opcode, Bytes& content);
  // Handles a data-section record (not Message, not Chunk); Message -> out (true).
  bool handle(uint8_t opcode, const uint8_t* content, size_t size, McapMessage* out);
  void readSummaryAndFooter();
  std::string where() const;

  std::string path_;
  std::ifstream in_;
  uint64_t offset_ = 0;
  uint32_t data_crc_ = 0;
  bool data_ended_ = false;
  std::string profile_, library_;
  std::map<uint16_t, McapSchema> schemas_;
  std::map<uint16_t, McapChannel> channels_;
  std::vector<McapMetadata> metadata_;
  std::optional<McapStatistics> statistics_;
  Bytes chunk_;        // the records of the chunk being read
  size_t chunk_pos_ = 0;
};

}  // namespace rotamag::record
