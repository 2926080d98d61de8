#pragma once
// The MCAP container's wire constants (MCAP specification, "Records" and "Serialization"): little-endian integers,
// strings and byte arrays with a uint32 length prefix (Chunk records: uint64), maps and arrays with a uint32 byte
// length prefix. Every record is opcode (uint8), content length (uint64), content. Shared by the writer and reader.
#include <cstdint>

namespace rotamag::record::mcap {

// 0x89 'M' 'C' 'A' 'P' '0' '\r' '\n': at the start and at the end of every file.
inline constexpr uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};

enum Opcode : uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// opcode + uint64 content length
inline constexpr uint64_t kRecordPrefix = 9;

}  // namespace rotamag::record::mcap
