// McapReader (mcap_reader.h). Record layouts: MCAP specification, "Records".
#include "rotamag/record/mcap_reader.h"

#include <cstring>
#include <stdexcept>

#include <zlib.h>

#include "rotamag/record/mcap_format.h"

namespace rotamag::record {

namespace {
uint32_t crc32Update(uint32_t crc, const uint8_t* data, size_t n) {
  while (n > 0) {
    const uInt step = static_cast<uInt>(std::min<size_t>(n, 1u << 30));
    crc = static_cast<uint32_t>(::crc32(crc, data, step));
    data += step;
    n -= step;
  }
  return crc;
}

// No single record of a rotamag recording comes near this; a larger length is a corrupt file, not a reason to
// allocate.
constexpr uint64_t kMaxRecord = 1ull << 32;
}  // namespace

McapReader::McapReader(const std::string& path) : path_(path), in_(path, std::ios::binary) {
  if (!in_) throw std::runtime_error("cannot open '" + path + "'");
  uint8_t magic[8];
  if (!in_.read(reinterpret_cast<char*>(magic), 8) || std::memcmp(magic, mcap::kMagic, 8) != 0) {
    throw McapFormatError("'" + path + "' is not an MCAP file (no leading magic)");
  }
  offset_ = 8;
  data_crc_ = crc32Update(0, magic, 8);
  uint8_t op = 0;
  Bytes content;
  if (!readRecord(op, content) || op != mcap::kHeader) throw McapFormatError(where() + ": the first record is not a Header");
  ByteCursor c(content.data(), content.size(), "Header");
  profile_ = c.getString("profile");
  library_ = c.getString("library");
}

std::string McapReader::where() const { return "'" + path_ + "' at byte " + std::to_string(offset_); }

bool McapReader::readRecord(uint8_t& opcode, Bytes& content) {
  uint8_t prefix[mcap::kRecordPrefix];
  if (!in_.read(reinterpret_cast<char*>(prefix), sizeof prefix)) {
    if (in_.gcount() == 0) return false;
    throw McapFormatError(where() + ": truncated record prefix");
  }
  opcode = prefix[0];
  uint64_t length = 0;
  for (int i = 0; i < 8; ++i) length |= static_cast<uint64_t>(prefix[1 + i]) << (8 * i);
  if (length > kMaxRecord) throw McapFormatError(where() + ": record length " + std::to_string(length) + " is not plausible");
  content.resize(length);
  if (length > 0 && !in_.read(reinterpret_cast<char*>(content.data()), static_cast<std::streamsize>(length))) {
    throw McapFormatError(where() + ": truncated record (opcode " + std::to_string(opcode) + ", " +
                          std::to_string(length) + " bytes)");
  }
  if (!data_ended_ && opcode != mcap::kDataEnd) {
    data_crc_ = crc32Update(data_crc_, prefix, sizeof prefix);
    data_crc_ = crc32Update(data_crc_, content.data(), content.size());
  }
  offset_ += sizeof prefix + length;
  return true;
}

bool McapReader::handle(uint8_t opcode, const uint8_t* content, size_t size, McapMessage* out) {
  switch (opcode) {
    case mcap::kSchema: {
      ByteCursor c(content, size, "Schema");
      McapSchema s;
      s.id = c.getInt<uint16_t>("id");
      s.name = c.getString("name");
      s.encoding = c.getString("encoding");
      s.data = c.getString("data");
      schemas_[s.id] = s;
      return false;
    }
    case mcap::kChannel: {
      ByteCursor c(content, size, "Channel");
      McapChannel ch;
      ch.id = c.getInt<uint16_t>("id");
      ch.schema_id = c.getInt<uint16_t>("schema_id");
      ch.topic = c.getString("topic");
      ch.message_encoding = c.getString("message_encoding");
      ch.metadata = c.getStringMap("metadata");
      if (ch.schema_id != 0 && schemas_.count(ch.schema_id) == 0) {
        throw McapFormatError(where() + ": channel '" + ch.topic + "' refers to schema " + std::to_string(ch.schema_id) +
                              " before any Schema record with that id");
      }
      channels_[ch.id] = ch;
      return false;
    }
    case mcap::kMessage: {
      ByteCursor c(content, size, "Message");
      out->channel_id = c.getInt<uint16_t>("channel_id");
      out->sequence = c.getInt<uint32_t>("sequence");
      out->log_time = c.getInt<uint64_t>("log_time");
      out->publish_time = c.getInt<uint64_t>("publish_time");
      const size_t n = c.left();
      const uint8_t* d = c.take(n, "data");
      out->data.assign(d, d + n);
      if (channels_.count(out->channel_id) == 0) {
        throw McapFormatError(where() + ": message on channel " + std::to_string(out->channel_id) +
                              " before its Channel record");
      }
      return true;
    }
    case mcap::kMetadata: {
      ByteCursor c(content, size, "Metadata");
      McapMetadata m;
      m.name = c.getString("name");
      m.metadata = c.getStringMap("metadata");
      metadata_.push_back(std::move(m));
      return false;
    }
    default:
      return false;  // indexes, attachments, unknown opcodes (the spec lets readers skip them)
  }
}

bool McapReader::next(McapMessage& out) {
  while (true) {
    if (chunk_pos_ < chunk_.size()) {
      ByteCursor c(chunk_.data() + chunk_pos_, chunk_.size() - chunk_pos_, "Chunk records");
      const uint8_t op = c.getInt<uint8_t>("opcode");
      const uint64_t len = c.getInt<uint64_t>("length");
      const uint8_t* content = c.take(len, "record");
      chunk_pos_ += mcap::kRecordPrefix + len;
      if (handle(op, content, len, &out)) return true;
      continue;
    }
    if (data_ended_) return false;
    uint8_t op = 0;
    Bytes content;
    if (!readRecord(op, content)) throw McapFormatError(where() + ": file ends before Data End (not closed?)");
    if (op == mcap::kChunk) {
      ByteCursor c(content.data(), content.size(), "Chunk");
      c.getInt<uint64_t>("message_start_time");
      c.getInt<uint64_t>("message_end_time");
      const uint64_t uncompressed_size = c.getInt<uint64_t>("uncompressed_size");
      const uint32_t crc = c.getInt<uint32_t>("uncompressed_crc");
      const std::string compression = c.getString("compression");
      const uint64_t n = c.getInt<uint64_t>("records length");
      const uint8_t* records = c.take(n, "records");
      if (!compression.empty()) {
        throw McapFormatError(where() + ": chunk compressed with '" + compression + "' (this reader reads uncompressed chunks)");
      }
      if (n != uncompressed_size) throw McapFormatError(where() + ": chunk records length differs from uncompressed_size");
      if (crc != 0 && crc32Update(0, records, n) != crc) throw McapFormatError(where() + ": chunk CRC mismatch");
      chunk_.assign(records, records + n);
      chunk_pos_ = 0;
      continue;
    }
    if (op == mcap::kDataEnd) {
      ByteCursor c(content.data(), content.size(), "DataEnd");
      const uint32_t crc = c.getInt<uint32_t>("data_section_crc");
      if (crc != 0 && crc != data_crc_) throw McapFormatError(where() + ": data section CRC mismatch");
      data_ended_ = true;
      readSummaryAndFooter();
      return false;
    }
    if (op == mcap::kFooter) throw McapFormatError(where() + ": Footer before Data End");
    if (handle(op, content.data(), content.size(), &out)) return true;
  }
}

void McapReader::readSummaryAndFooter() {
  const uint64_t summary_start_here = offset_;
  uint32_t summary_crc = 0;
  while (true) {
    uint8_t op = 0;
    Bytes content;
    if (!readRecord(op, content)) throw McapFormatError(where() + ": no Footer");
    if (op == mcap::kFooter) {
      ByteCursor c(content.data(), content.size(), "Footer");
      const uint64_t summary_start = c.getInt<uint64_t>("summary_start");
      c.getInt<uint64_t>("summary_offset_start");
      const uint32_t crc = c.getInt<uint32_t>("summary_crc");
      if (summary_start != 0 && summary_start != summary_start_here) {
        throw McapFormatError(where() + ": footer's summary_start " + std::to_string(summary_start) +
                              " is not where the summary starts (" + std::to_string(summary_start_here) + ")");
      }
      if (crc != 0 && summary_start != 0) {
        uint8_t prefix[mcap::kRecordPrefix];
        prefix[0] = op;
        for (int i = 0; i < 8; ++i) prefix[1 + i] = static_cast<uint8_t>(static_cast<uint64_t>(content.size()) >> (8 * i));
        summary_crc = crc32Update(summary_crc, prefix, sizeof prefix);
        summary_crc = crc32Update(summary_crc, content.data(), 16);
        if (summary_crc != crc) throw McapFormatError(where() + ": summary CRC mismatch");
      }
      break;
    }
    uint8_t prefix[mcap::kRecordPrefix];
    prefix[0] = op;
    for (int i = 0; i < 8; ++i) prefix[1 + i] = static_cast<uint8_t>(static_cast<uint64_t>(content.size()) >> (8 * i));
    summary_crc = crc32Update(summary_crc, prefix, sizeof prefix);
    summary_crc = crc32Update(summary_crc, content.data(), content.size());
    if (op == mcap::kStatistics) {
      ByteCursor c(content.data(), content.size(), "Statistics");
      McapStatistics s;
      s.message_count = c.getInt<uint64_t>("message_count");
      s.schema_count = c.getInt<uint16_t>("schema_count");
      s.channel_count = c.getInt<uint32_t>("channel_count");
      s.attachment_count = c.getInt<uint32_t>("attachment_count");
      s.metadata_count = c.getInt<uint32_t>("metadata_count");
      s.chunk_count = c.getInt<uint32_t>("chunk_count");
      s.message_start_time = c.getInt<uint64_t>("message_start_time");
      s.message_end_time = c.getInt<uint64_t>("message_end_time");
      const uint32_t n = c.getInt<uint32_t>("channel_message_counts length");
      ByteCursor m(c.take(n, "channel_message_counts"), n, "Statistics.channel_message_counts");
      while (m.left() > 0) {
        const uint16_t ch = m.getInt<uint16_t>("channel");
        s.channel_message_counts[ch] = m.getInt<uint64_t>("count");
      }
      statistics_ = s;
    }
  }
  uint8_t magic[8];
  if (!in_.read(reinterpret_cast<char*>(magic), 8) || std::memcmp(magic, mcap::kMagic, 8) != 0) {
    throw McapFormatError(where() + ": no trailing magic after the Footer");
  }
}

void McapReader::skipToEnd() {
  McapMessage m;
  while (next(m)) {
  }
}

const McapChannel* McapReader::channelOf(const std::string& topic) const {
  for (const auto& [id, c] : channels_)
    if (c.topic == topic) return &c;
  return nullptr;
}

}  // namespace rotamag::record
