// McapWriter (mcap_writer.h). Record layouts: MCAP specification, "Records".
#include "rotamag/record/mcap_writer.h"

#include <cerrno>
#include <cstring>
#include <iostream>
#include <stdexcept>

#include <zlib.h>

#include "rotamag/record/mcap_format.h"

namespace rotamag::record {

namespace {
uint32_t crc32Update(uint32_t crc, const uint8_t* data, size_t n) {
  // zlib's crc32 is the CRC-32 (IEEE 802.3, reflected, init and xor 0xFFFFFFFF) MCAP specifies.
  while (n > 0) {
    const uInt step = static_cast<uInt>(std::min<size_t>(n, 1u << 30));
    crc = static_cast<uint32_t>(::crc32(crc, data, step));
    data += step;
    n -= step;
  }
  return crc;
}

Bytes record(uint8_t opcode, const Bytes& content) {
  Bytes r;
  r.reserve(content.size() + mcap::kRecordPrefix);
  r.push_back(opcode);
  putInt<uint64_t>(r, content.size());
  r.insert(r.end(), content.begin(), content.end());
  return r;
}

Bytes schemaContent(const McapSchema& s) {
  Bytes b;
  putInt<uint16_t>(b, s.id);
  putString(b, s.name);
  putString(b, s.encoding);
  putString(b, s.data);  // Bytes: uint32 length + data, the same layout as a String
  return b;
}

Bytes channelContent(const McapChannel& c) {
  Bytes b;
  putInt<uint16_t>(b, c.id);
  putInt<uint16_t>(b, c.schema_id);
  putString(b, c.topic);
  putString(b, c.message_encoding);
  putStringMap(b, c.metadata);
  return b;
}
}  // namespace

McapWriter::McapWriter(const std::string& path, McapWriterOptions options) : path_(path), options_(std::move(options)) {
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) throw std::runtime_error("cannot create '" + path + "': " + std::strerror(errno));
  file_buffer_.resize(1u << 20);
  std::setvbuf(file_, file_buffer_.data(), _IOFBF, file_buffer_.size());
  emit(mcap::kMagic, sizeof mcap::kMagic);
  Bytes h;
  putString(h, options_.profile);
  putString(h, options_.library);
  emitRecord(mcap::kHeader, h);
}

McapWriter::~McapWriter() {
  try {
    close();
  } catch (const std::exception& e) {
    std::cerr << "McapWriter: " << e.what() << std::endl;
  }
}

void McapWriter::emit(const uint8_t* data, size_t n) {
  if (n > 0 && std::fwrite(data, 1, n, file_) != n) {
    throw std::runtime_error("cannot write '" + path_ + "': " + std::strerror(errno));
  }
  offset_ += n;
  if (in_summary_) {
    summary_crc_ = crc32Update(summary_crc_, data, n);
  } else {
    data_crc_ = crc32Update(data_crc_, data, n);
  }
}

void McapWriter::emitRecord(uint8_t opcode, const Bytes& content) {
  uint8_t prefix[mcap::kRecordPrefix];
  prefix[0] = opcode;
  for (int i = 0; i < 8; ++i) prefix[1 + i] = static_cast<uint8_t>(static_cast<uint64_t>(content.size()) >> (8 * i));
  emit(prefix, sizeof prefix);
  emit(content.data(), content.size());
}

uint16_t McapWriter::addSchema(const std::string& name, const std::string& encoding, const std::string& data) {
  if (file_ == nullptr) throw std::logic_error("McapWriter: addSchema after close");
  McapSchema s{static_cast<uint16_t>(schemas_.size() + 1), name, encoding, data};
  emitRecord(mcap::kSchema, schemaContent(s));
  schemas_.push_back(s);
  stats_.schema_count = static_cast<uint16_t>(schemas_.size());
  return s.id;
}

uint16_t McapWriter::addChannel(uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                                const std::map<std::string, std::string>& metadata) {
  if (file_ == nullptr) throw std::logic_error("McapWriter: addChannel after close");
  if (schema_id > schemas_.size()) throw std::invalid_argument("McapWriter: unknown schema id " + std::to_string(schema_id));
  McapChannel c{static_cast<uint16_t>(channels_.size() + 1), schema_id, topic, message_encoding, metadata};
  emitRecord(mcap::kChannel, channelContent(c));
  channels_.push_back(c);
  stats_.channel_count = static_cast<uint32_t>(channels_.size());
  stats_.channel_message_counts[c.id] = 0;
  return c.id;
}

void McapWriter::addMetadata(const std::string& name, const std::map<std::string, std::string>& metadata) {
  if (file_ == nullptr) throw std::logic_error("McapWriter: addMetadata after close");
  Bytes b;
  putString(b, name);
  putStringMap(b, metadata);
  metadata_index_.push_back({offset_, b.size() + mcap::kRecordPrefix, name});
  emitRecord(mcap::kMetadata, b);
  ++stats_.metadata_count;
}

void McapWriter::write(uint16_t channel_id, uint32_t sequence, uint64_t log_time, uint64_t publish_time,
                       const uint8_t* data, size_t size) {
  if (file_ == nullptr) throw std::logic_error("McapWriter: write after close");
  if (channel_id == 0 || channel_id > channels_.size()) {
    throw std::invalid_argument("McapWriter: unknown channel id " + std::to_string(channel_id));
  }
  if (chunk_.empty()) {
    chunk_start_time_ = chunk_end_time_ = log_time;
  }
  chunk_start_time_ = std::min(chunk_start_time_, log_time);
  chunk_end_time_ = std::max(chunk_end_time_, log_time);
  chunk_index_entries_[channel_id].emplace_back(log_time, chunk_.size());
  chunk_.push_back(mcap::kMessage);
  putInt<uint64_t>(chunk_, 2 + 4 + 8 + 8 + size);
  putInt<uint16_t>(chunk_, channel_id);
  putInt<uint32_t>(chunk_, sequence);
  putInt<uint64_t>(chunk_, log_time);
  putInt<uint64_t>(chunk_, publish_time);
  chunk_.insert(chunk_.end(), data, data + size);

  if (stats_.message_count == 0) stats_.message_start_time = stats_.message_end_time = log_time;
  stats_.message_start_time = std::min(stats_.message_start_time, log_time);
  stats_.message_end_time = std::max(stats_.message_end_time, log_time);
  ++stats_.message_count;
  ++stats_.channel_message_counts[channel_id];
  if (chunk_.size() >= options_.chunk_size) flushChunk();
}

void McapWriter::flushChunk() {
  if (chunk_.empty()) return;
  const uint64_t chunk_start = offset_;
  // Chunk: message_start_time, message_end_time, uncompressed_size, uncompressed_crc, compression "",
  // records (uint64 length + bytes). Written in pieces so the records are not copied once more.
  Bytes head;
  putInt<uint64_t>(head, chunk_start_time_);
  putInt<uint64_t>(head, chunk_end_time_);
  putInt<uint64_t>(head, chunk_.size());
  putInt<uint32_t>(head, crc32Update(0, chunk_.data(), chunk_.size()));
  putString(head, "");
  putInt<uint64_t>(head, chunk_.size());
  Bytes prefix;
  prefix.push_back(mcap::kChunk);
  putInt<uint64_t>(prefix, head.size() + chunk_.size());
  emit(prefix.data(), prefix.size());
  emit(head.data(), head.size());
  emit(chunk_.data(), chunk_.size());
  const uint64_t chunk_length = offset_ - chunk_start;

  // Message Index per channel right after the chunk: channel_id, Array<Tuple<log_time, offset>>.
  const uint64_t index_start = offset_;
  std::map<uint16_t, uint64_t> index_offsets;
  for (const auto& [channel, entries] : chunk_index_entries_) {
    Bytes b;
    putInt<uint16_t>(b, channel);
    putInt<uint32_t>(b, static_cast<uint32_t>(entries.size() * 16));
    for (const auto& [t, off] : entries) {
      putInt<uint64_t>(b, t);
      putInt<uint64_t>(b, off);
    }
    index_offsets[channel] = offset_;
    emitRecord(mcap::kMessageIndex, b);
  }

  // Chunk Index for the summary: message_start_time, message_end_time, chunk_start_offset, chunk_length,
  // message_index_offsets Map<uint16,uint64>, message_index_length, compression, compressed_size, uncompressed_size.
  Bytes ci;
  putInt<uint64_t>(ci, chunk_start_time_);
  putInt<uint64_t>(ci, chunk_end_time_);
  putInt<uint64_t>(ci, chunk_start);
  putInt<uint64_t>(ci, chunk_length);
  putInt<uint32_t>(ci, static_cast<uint32_t>(index_offsets.size() * 10));
  for (const auto& [channel, off] : index_offsets) {
    putInt<uint16_t>(ci, channel);
    putInt<uint64_t>(ci, off);
  }
  putInt<uint64_t>(ci, offset_ - index_start);
  putString(ci, "");
  putInt<uint64_t>(ci, chunk_.size());
  putInt<uint64_t>(ci, chunk_.size());
  const Bytes r = record(mcap::kChunkIndex, ci);
  chunk_indexes_.insert(chunk_indexes_.end(), r.begin(), r.end());

  ++stats_.chunk_count;
  chunk_.clear();
  chunk_index_entries_.clear();
}

void McapWriter::close() {
  if (file_ == nullptr) return;
  flushChunk();
  Bytes de;
  putInt<uint32_t>(de, data_crc_);  // the CRC of everything before this record
  emitRecord(mcap::kDataEnd, de);

  // Summary: one group per record kind, each remembered for the Summary Offset section.
  in_summary_ = true;
  summary_crc_ = 0;
  const uint64_t summary_start = offset_;
  struct Group {
    uint8_t opcode;
    uint64_t start, length;
  };
  std::vector<Group> groups;
  auto group = [&](uint8_t opcode, const Bytes& records) {
    if (records.empty()) return;
    const uint64_t start = offset_;
    emit(records.data(), records.size());
    groups.push_back({opcode, start, offset_ - start});
  };
  Bytes schemas, channels, stats, metadata_index;
  for (const auto& s : schemas_) {
    const Bytes r = record(mcap::kSchema, schemaContent(s));
    schemas.insert(schemas.end(), r.begin(), r.end());
  }
  for (const auto& c : channels_) {
    const Bytes r = record(mcap::kChannel, channelContent(c));
    channels.insert(channels.end(), r.begin(), r.end());
  }
  {
    Bytes b;
    putInt<uint64_t>(b, stats_.message_count);
    putInt<uint16_t>(b, stats_.schema_count);
    putInt<uint32_t>(b, stats_.channel_count);
    putInt<uint32_t>(b, stats_.attachment_count);
    putInt<uint32_t>(b, stats_.metadata_count);
    putInt<uint32_t>(b, stats_.chunk_count);
    putInt<uint64_t>(b, stats_.message_start_time);
    putInt<uint64_t>(b, stats_.message_end_time);
    putInt<uint32_t>(b, static_cast<uint32_t>(stats_.channel_message_counts.size() * 10));
    for (const auto& [channel, n] : stats_.channel_message_counts) {
      putInt<uint16_t>(b, channel);
      putInt<uint64_t>(b, n);
    }
    stats = record(mcap::kStatistics, b);
  }
  for (const auto& m : metadata_index_) {
    Bytes b;
    putInt<uint64_t>(b, m.offset);
    putInt<uint64_t>(b, m.length);
    putString(b, m.name);
    const Bytes r = record(mcap::kMetadataIndex, b);
    metadata_index.insert(metadata_index.end(), r.begin(), r.end());
  }
  group(mcap::kSchema, schemas);
  group(mcap::kChannel, channels);
  group(mcap::kStatistics, stats);
  group(mcap::kChunkIndex, chunk_indexes_);
  group(mcap::kMetadataIndex, metadata_index);

  const uint64_t summary_offset_start = offset_;
  for (const auto& g : groups) {
    Bytes b;
    b.push_back(g.opcode);
    putInt<uint64_t>(b, g.start);
    putInt<uint64_t>(b, g.length);
    emitRecord(mcap::kSummaryOffset, b);
  }
  // Footer: summary_start, summary_offset_start, summary_crc. The CRC covers the summary start up to and
  // including summary_offset_start of this record.
  Bytes footer_head;
  footer_head.push_back(mcap::kFooter);
  putInt<uint64_t>(footer_head, 8 + 8 + 4);
  putInt<uint64_t>(footer_head, summary_start);
  putInt<uint64_t>(footer_head, summary_offset_start);
  emit(footer_head.data(), footer_head.size());
  Bytes crc;
  putInt<uint32_t>(crc, summary_crc_);
  emit(crc.data(), crc.size());
  emit(mcap::kMagic, sizeof mcap::kMagic);

  std::FILE* f = file_;
  file_ = nullptr;
  if (std::fclose(f) != 0) throw std::runtime_error("cannot close '" + path_ + "': " + std::strerror(errno));
}

}  // namespace rotamag::record
