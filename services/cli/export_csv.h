#pragma once
// `rotamag export --csv`: one decoded sample (JSON from rotamag/dds/cdr_decode.h) flattened into named columns
// for a spreadsheet or a paper's plot: nested members joined with '.', array and sequence elements as [i]
// ("position.x", "current[2]"), enums by literal name. A sequence or array longer than `max_elements` (a camera
// frame's pixels) becomes one column "<name>.size" holding its length. RFC 4180 quoting.
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace rotamag::cli {

using CsvRow = std::vector<std::pair<std::string, std::string>>;  // column name, value, in field order

CsvRow flattenSample(const nlohmann::ordered_json& sample, size_t max_elements = 64);

// A field quoted when it holds a comma, a quote or a line break (quotes doubled).
std::string csvField(const std::string& value);

// Columns in first-seen order over all rows, so samples whose sequences differ in length share one header.
class CsvColumns {
 public:
  void add(const CsvRow& row);
  const std::vector<std::string>& names() const { return names_; }
  std::string header() const;
  // `row` in the order of names(); a column the row lacks stays empty.
  std::string line(const CsvRow& row) const;

 private:
  std::vector<std::string> names_;
  std::vector<std::pair<std::string, size_t>> index_;  // sorted by name
};

}  // namespace rotamag::cli
