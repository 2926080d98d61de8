// omgidlSchema (idl_schema.h).
#include "rotamag/record/idl_schema.h"

#include <functional>
#include <regex>
#include <set>
#include <stdexcept>

namespace rotamag::record {

namespace {
const IdlFile* byName(const std::vector<IdlFile>& files, const std::string& name) {
  for (const auto& f : files)
    if (f.name == name) return &f;
  return nullptr;
}

// The file names a text #includes, and the text without those lines.
std::string withoutIncludes(const std::string& text, std::vector<std::string>* included) {
  static const std::regex include_line(R"re(\s*#include\s*["<]([^">]+)[">].*)re");
  std::string out;
  size_t start = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(start, end - start);
    std::smatch m;
    if (std::regex_match(line, m, include_line)) {
      if (included != nullptr) included->push_back(m[1].str());
    } else {
      out += line + "\n";
    }
    start = end + 1;
  }
  return out;
}

// Whether `text` declares `name` inside the modules `modules` (outermost first). A light scan, not a parser: the
// module nesting is followed by counting braces, which rotamag's IDL (no braces in comments or strings) allows.
bool declares(const std::string& text, const std::vector<std::string>& modules, const std::string& name) {
  static const std::regex token(R"re(//[^\n]*|/\*[\s\S]*?\*/|\bmodule\s+(\w+)\s*\{|\b(?:struct|enum|union|typedef[^;]*?)\s+(\w+)\s*[{;]|[{}])re");
  std::vector<std::string> stack;  // open scopes: module names, "" for other braces
  for (auto it = std::sregex_iterator(text.begin(), text.end(), token); it != std::sregex_iterator(); ++it) {
    const std::smatch& m = *it;
    const std::string t = m.str();
    if (t.rfind("//", 0) == 0 || t.rfind("/*", 0) == 0) continue;
    if (m[1].matched) {
      stack.push_back(m[1].str());
    } else if (m[2].matched) {
      if (m[2].str() == name && stack == modules) return true;
      if (t.back() == '{') stack.push_back("");
    } else if (t == "{") {
      stack.push_back("");
    } else if (t == "}" && !stack.empty()) {
      stack.pop_back();
    }
  }
  return false;
}
}  // namespace

std::optional<std::string> omgidlSchema(const std::string& type_name, const std::vector<IdlFile>& files) {
  std::vector<std::string> parts;
  for (size_t start = 0;;) {
    const size_t sep = type_name.find("::", start);
    parts.push_back(type_name.substr(start, sep == std::string::npos ? std::string::npos : sep - start));
    if (sep == std::string::npos) break;
    start = sep + 2;
  }
  const std::string name = parts.back();
  parts.pop_back();
  const IdlFile* defining = nullptr;
  for (const auto& f : files) {
    if (declares(f.text, parts, name)) {
      defining = &f;
      break;
    }
  }
  if (defining == nullptr) return std::nullopt;

  std::string out;
  std::set<std::string> done;
  std::function<void(const IdlFile&)> add = [&](const IdlFile& f) {
    if (!done.insert(f.name).second) return;
    std::vector<std::string> included;
    const std::string body = withoutIncludes(f.text, &included);
    for (const auto& name : included) {
      const IdlFile* inc = byName(files, name);
      if (inc == nullptr) throw std::invalid_argument(f.name + " includes '" + name + "', which is not an embedded IDL file");
      add(*inc);
    }
    out += "// " + f.name + "\n" + body;
  };
  add(*defining);
  return out;
}

}  // namespace rotamag::record
