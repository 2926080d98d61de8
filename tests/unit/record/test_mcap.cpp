// The MCAP writer and reader (common/record): a round trip through several chunks, the CRCs recomputed here
// with a bitwise CRC-32 (not zlib's table), the record layout of the file start checked byte by byte against
// the specification, and corrupt files refused.
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "rotamag/record/mcap_reader.h"
#include "rotamag/record/mcap_writer.h"

namespace {

using namespace rotamag::record;

std::string tmpPath(const std::string& name) {
  return ::testing::TempDir() + "/rotamag_record_" + name + "_" + std::to_string(::getpid()) + ".mcap";
}

std::vector<uint8_t> slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::vector<uint8_t>((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

// CRC-32/ISO-HDLC bit by bit (polynomial 0xEDB88320 reflected, init and final xor 0xFFFFFFFF).
uint32_t bitwiseCrc32(const uint8_t* p, size_t n) {
  uint32_t c = 0xFFFFFFFFu;
  for (size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return c ^ 0xFFFFFFFFu;
}

uint64_t le(const std::vector<uint8_t>& b, size_t at, int bytes) {
  uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= static_cast<uint64_t>(b.at(at + i)) << (8 * i);
  return v;
}

struct Sent {
  uint16_t channel;
  uint32_t seq;
  uint64_t log, pub;
  std::vector<uint8_t> data;
};

// Two channels, 300 messages of random sizes (up to 20 kB) in 64 kB chunks: many chunks, messages spanning
// none of them.
std::vector<Sent> writeSample(const std::string& path, McapStatistics* stats = nullptr) {
  McapWriterOptions o;
  o.profile = "";
  o.library = "rotamag test";
  o.chunk_size = 64 * 1024;
  McapWriter w(path, o);
  const uint16_t s1 = w.addSchema("rotamag::msg::Vector3", "omgidl", "module rotamag { module msg { struct Vector3 { double x; double y; double z; }; }; };");
  const uint16_t c1 = w.addChannel(s1, "rotamag/a", "cdr", {{"reliable", "true"}});
  const uint16_t c2 = w.addChannel(0, "rotamag/b", "cdr", {});
  w.addMetadata("rotamag", {{"version", "0.1.0"}, {"note", "x"}});
  std::mt19937 rng(7);
  std::vector<Sent> sent;
  for (uint32_t i = 0; i < 300; ++i) {
    Sent s;
    s.channel = (i % 3 == 0) ? c2 : c1;
    s.seq = i + 1;
    s.log = 1'700'000'000'000'000'000ull + i * 1'000'000ull;
    s.pub = s.log - 12345;
    s.data.resize(rng() % 20000);
    for (auto& b : s.data) b = static_cast<uint8_t>(rng());
    w.write(s.channel, s.seq, s.log, s.pub, s.data.data(), s.data.size());
    sent.push_back(std::move(s));
  }
  w.addMetadata("late", {{"k", "v"}});  // metadata after messages: between chunks
  w.close();
  if (stats) *stats = w.statistics();
  return sent;
}

TEST(Mcap, RoundTripThroughManyChunks) {
  const std::string path = tmpPath("roundtrip");
  McapStatistics written;
  const auto sent = writeSample(path, &written);
  EXPECT_GT(written.chunk_count, 20u);
  McapReader r(path);
  EXPECT_EQ(r.library(), "rotamag test");
  McapMessage m;
  size_t i = 0;
  while (r.next(m)) {
    ASSERT_LT(i, sent.size());
    EXPECT_EQ(m.channel_id, sent[i].channel);
    EXPECT_EQ(m.sequence, sent[i].seq);
    EXPECT_EQ(m.log_time, sent[i].log);
    EXPECT_EQ(m.publish_time, sent[i].pub);
    EXPECT_EQ(m.data, sent[i].data) << "message " << i;
    ++i;
  }
  EXPECT_EQ(i, sent.size());
  ASSERT_EQ(r.channels().size(), 2u);
  EXPECT_EQ(r.channels().at(1).topic, "rotamag/a");
  EXPECT_EQ(r.channels().at(1).metadata.at("reliable"), "true");
  EXPECT_EQ(r.channels().at(2).schema_id, 0);
  ASSERT_EQ(r.schemas().size(), 1u);
  EXPECT_EQ(r.schemas().at(1).encoding, "omgidl");
  ASSERT_EQ(r.metadata().size(), 2u);
  EXPECT_EQ(r.metadata()[0].metadata.at("version"), "0.1.0");
  EXPECT_EQ(r.metadata()[1].name, "late");
  ASSERT_TRUE(r.statistics().has_value());
  const McapStatistics& s = *r.statistics();
  EXPECT_EQ(s.message_count, 300u);
  EXPECT_EQ(s.channel_message_counts.at(1), 200u);
  EXPECT_EQ(s.channel_message_counts.at(2), 100u);
  EXPECT_EQ(s.chunk_count, written.chunk_count);
  EXPECT_EQ(s.metadata_count, 2u);
  EXPECT_EQ(s.message_start_time, sent.front().log);
  EXPECT_EQ(s.message_end_time, sent.back().log);
  std::remove(path.c_str());
}

// Magic, Header record, footer and trailing magic where the specification puts them; the data-section and
// summary CRCs equal a bitwise CRC-32 of the byte ranges the specification names.
TEST(Mcap, LayoutAndCrcsFollowTheSpecification) {
  const std::string path = tmpPath("layout");
  writeSample(path);
  const auto b = slurp(path);
  const uint8_t magic[8] = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};
  ASSERT_GT(b.size(), 100u);
  EXPECT_TRUE(std::equal(magic, magic + 8, b.begin()));
  EXPECT_TRUE(std::equal(magic, magic + 8, b.end() - 8));
  // Header: opcode 1, length = 4 + 0 (profile "") + 4 + 12 ("rotamag test").
  EXPECT_EQ(b[8], 0x01);
  EXPECT_EQ(le(b, 9, 8), 4u + 0u + 4u + 12u);
  EXPECT_EQ(le(b, 17, 4), 0u);
  EXPECT_EQ(le(b, 21, 4), 12u);
  // Footer: the 29 bytes (opcode, length 20, summary_start, summary_offset_start, summary_crc) before the magic.
  const size_t footer = b.size() - 8 - 29;
  ASSERT_EQ(b[footer], 0x02);
  EXPECT_EQ(le(b, footer + 1, 8), 20u);
  const uint64_t summary_start = le(b, footer + 9, 8);
  const uint64_t summary_offset_start = le(b, footer + 17, 8);
  const uint32_t summary_crc = static_cast<uint32_t>(le(b, footer + 25, 4));
  ASSERT_LT(summary_start, summary_offset_start);
  ASSERT_LT(summary_offset_start, footer);
  EXPECT_EQ(summary_crc, bitwiseCrc32(b.data() + summary_start, footer + 25 - summary_start));
  // Data End (opcode 0x0F, length 4) is the record just before the summary; its CRC covers all before it.
  const size_t data_end = summary_start - 13;
  ASSERT_EQ(b[data_end], 0x0F);
  EXPECT_EQ(le(b, data_end + 1, 8), 4u);
  EXPECT_EQ(static_cast<uint32_t>(le(b, data_end + 9, 4)), bitwiseCrc32(b.data(), data_end));
  // Summary offsets: each names a group whose records all carry that opcode and which tile the summary.
  size_t at = summary_offset_start, expect_start = summary_start;
  int groups = 0;
  while (at < footer) {
    ASSERT_EQ(b[at], 0x0E);
    const uint8_t op = b[at + 9];
    const uint64_t start = le(b, at + 10, 8), length = le(b, at + 18, 8);
    EXPECT_EQ(start, expect_start);
    for (size_t r = start; r < start + length; r += 9 + le(b, r + 1, 8)) EXPECT_EQ(b[r], op) << "group " << int(op);
    expect_start = start + length;
    at += 9 + le(b, at + 1, 8);
    ++groups;
  }
  EXPECT_EQ(expect_start, summary_offset_start);
  EXPECT_EQ(groups, 5);  // schemas, channels, statistics, chunk indexes, metadata indexes
  std::remove(path.c_str());
}

TEST(Mcap, CorruptPayloadIsRefusedByTheChunkCrc) {
  const std::string path = tmpPath("corrupt");
  writeSample(path);
  auto b = slurp(path);
  // A byte well inside the first chunk's records (the first chunk starts after header, schema, 2 channels, metadata).
  b[2000] ^= 0x40;
  {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
  }
  McapReader r(path);
  McapMessage m;
  EXPECT_THROW(
      {
        while (r.next(m)) {
        }
      },
      McapFormatError);
  std::remove(path.c_str());
}

TEST(Mcap, TruncatedFileIsRefused) {
  const std::string path = tmpPath("truncated");
  writeSample(path);
  auto b = slurp(path);
  b.resize(b.size() / 2);
  {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
  }
  McapReader r(path);
  McapMessage m;
  try {
    while (r.next(m)) {
    }
    FAIL() << "a half file read to the end";
  } catch (const McapFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}

TEST(Mcap, NotAnMcapFile) {
  const std::string path = tmpPath("notmcap");
  {
    std::ofstream f(path);
    f << "hello, this is not a recording\n";
  }
  EXPECT_THROW(McapReader r(path), McapFormatError);
  std::remove(path.c_str());
}

TEST(Mcap, UnknownChannelIsRefusedOnWrite) {
  const std::string path = tmpPath("unknown_channel");
  McapWriter w(path);
  const uint8_t d[4] = {0, 1, 0, 0};
  EXPECT_THROW(w.write(1, 1, 1, 1, d, 4), std::invalid_argument);
  w.close();
  McapReader r(path);
  McapMessage m;
  EXPECT_FALSE(r.next(m));
  ASSERT_TRUE(r.statistics().has_value());
  EXPECT_EQ(r.statistics()->message_count, 0u);
  std::remove(path.c_str());
}

}  // namespace
