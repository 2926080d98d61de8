#pragma once
// JSON -> YAML text for `rotamag echo --yaml`: objects become maps (members in order), arrays of numbers flow
// style ([1, 2, 3]) so a 9-element matrix stays on one line, doubles with 17 significant digits (round trip).
#include <string>

#include <nlohmann/json.hpp>

namespace rotamag::cli {

std::string yamlFromJson(const nlohmann::ordered_json& value);

}  // namespace rotamag::cli
