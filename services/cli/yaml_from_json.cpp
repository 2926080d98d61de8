// yamlFromJson (yaml_from_json.h), with yaml-cpp's emitter.
#include "yaml_from_json.h"

#include <yaml-cpp/yaml.h>

namespace rotamag::cli {

namespace {
bool allScalars(const nlohmann::ordered_json& a) {
  for (const auto& v : a) {
    if (v.is_structured()) return false;
  }
  return true;
}

void emit(YAML::Emitter& out, const nlohmann::ordered_json& v) {
  switch (v.type()) {
    case nlohmann::ordered_json::value_t::object:
      out << YAML::BeginMap;
      for (const auto& [k, m] : v.items()) {
        out << YAML::Key << k << YAML::Value;
        emit(out, m);
      }
      out << YAML::EndMap;
      break;
    case nlohmann::ordered_json::value_t::array:
      if (allScalars(v)) out << YAML::Flow;
      out << YAML::BeginSeq;
      for (const auto& m : v) emit(out, m);
      out << YAML::EndSeq;
      break;
    case nlohmann::ordered_json::value_t::string: out << YAML::DoubleQuoted << v.get<std::string>(); break;
    case nlohmann::ordered_json::value_t::boolean: out << v.get<bool>(); break;
    case nlohmann::ordered_json::value_t::number_unsigned: out << v.get<uint64_t>(); break;
    case nlohmann::ordered_json::value_t::number_integer: out << v.get<int64_t>(); break;
    case nlohmann::ordered_json::value_t::number_float: out << v.get<double>(); break;
    default: out << YAML::Null; break;
  }
}
}  // namespace

std::string yamlFromJson(const nlohmann::ordered_json& value) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  emit(out, value);
  return out.c_str();
}

}  // namespace rotamag::cli
