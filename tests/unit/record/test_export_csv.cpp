// `rotamag export --csv`: flattening a decoded sample into columns, RFC 4180 quoting, one header over samples
// whose sequences differ in length.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "export_csv.h"

namespace {

using rotamag::cli::CsvColumns;
using rotamag::cli::csvField;
using rotamag::cli::flattenSample;

TEST(ExportCsv, NestedMembersArraysAndLongSequences) {
  const auto j = nlohmann::ordered_json::parse(
      R"({"header": {"stamp_ns": 12, "frame_id": "world"}, "current": [1.5, -2, 0.1], "mode": "DRIVE_RUNNING",
          "ok": true, "data": [1, 2, 3, 4, 5]})");
  const auto row = flattenSample(j, 4);
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"header.stamp_ns", "12"}, {"header.frame_id", "world"}, {"current[0]", "1.5"}, {"current[1]", "-2"},
      {"current[2]", "0.1"},     {"mode", "DRIVE_RUNNING"},    {"ok", "true"},        {"data.size", "5"}};
  EXPECT_EQ(row, expected);
}

TEST(ExportCsv, DoublesRoundTripExactly) {
  const double x = 1.0 / 3.0 * 1e-5;
  nlohmann::ordered_json j;
  j["x"] = x;
  const auto row = flattenSample(j);
  ASSERT_EQ(row.size(), 1u);
  EXPECT_EQ(std::stod(row[0].second), x);
}

TEST(ExportCsv, QuotingFollowsRfc4180) {
  EXPECT_EQ(csvField("plain"), "plain");
  EXPECT_EQ(csvField("a,b"), "\"a,b\"");
  EXPECT_EQ(csvField("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csvField("two\nlines"), "\"two\nlines\"");
}

TEST(ExportCsv, ColumnsAreTheUnionInFirstSeenOrder) {
  CsvColumns c;
  const rotamag::cli::CsvRow a = {{"t", "1"}, {"w[0]", "a"}};
  const rotamag::cli::CsvRow b = {{"t", "2"}, {"w[0]", "b"}, {"w[1]", "c"}};
  c.add(a);
  c.add(b);
  EXPECT_EQ(c.header(), "t,w[0],w[1]");
  EXPECT_EQ(c.line(a), "1,a,");
  EXPECT_EQ(c.line(b), "2,b,c");
}

}  // namespace
