// Flattening decoded samples into CSV (export_csv.h).
#include "export_csv.h"

#include <algorithm>

namespace rotamag::cli {

namespace {
void flatten(const nlohmann::ordered_json& v, const std::string& name, size_t max_elements, CsvRow& out) {
  if (v.is_object()) {
    for (auto it = v.begin(); it != v.end(); ++it) flatten(it.value(), name.empty() ? it.key() : name + "." + it.key(), max_elements, out);
  } else if (v.is_array()) {
    if (v.size() > max_elements) {
      out.emplace_back(name + ".size", std::to_string(v.size()));
      return;
    }
    for (size_t i = 0; i < v.size(); ++i) flatten(v[i], name + "[" + std::to_string(i) + "]", max_elements, out);
  } else if (v.is_string()) {
    out.emplace_back(name, v.get<std::string>());
  } else if (v.is_null()) {
    out.emplace_back(name, "");
  } else {
    out.emplace_back(name, v.dump());  // numbers (doubles round-trip: shortest exact form), booleans
  }
}
}  // namespace

CsvRow flattenSample(const nlohmann::ordered_json& sample, size_t max_elements) {
  CsvRow row;
  flatten(sample, "", max_elements, row);
  return row;
}

std::string csvField(const std::string& value) {
  if (value.find_first_of(",\"\r\n") == std::string::npos) return value;
  std::string s = "\"";
  for (char c : value) {
    if (c == '"') s += '"';
    s += c;
  }
  return s + "\"";
}

void CsvColumns::add(const CsvRow& row) {
  for (const auto& [name, value] : row) {
    auto it = std::lower_bound(index_.begin(), index_.end(), name,
                               [](const auto& e, const std::string& n) { return e.first < n; });
    if (it != index_.end() && it->first == name) continue;
    index_.insert(it, {name, names_.size()});
    names_.push_back(name);
  }
}

std::string CsvColumns::header() const {
  std::string s;
  for (size_t i = 0; i < names_.size(); ++i) s += (i ? "," : "") + csvField(names_[i]);
  return s;
}

std::string CsvColumns::line(const CsvRow& row) const {
  std::vector<const std::string*> values(names_.size(), nullptr);
  for (const auto& [name, value] : row) {
    auto it = std::lower_bound(index_.begin(), index_.end(), name,
                               [](const auto& e, const std::string& n) { return e.first < n; });
    if (it != index_.end() && it->first == name) values[it->second] = &value;
  }
  std::string s;
  for (size_t i = 0; i < values.size(); ++i) {
    if (i) s += ',';
    if (values[i]) s += csvField(*values[i]);
  }
  return s;
}

}  // namespace rotamag::cli
