#pragma once
// Test helper: the shipped planner.yaml with one piece of text replaced, written to `dir` (its calibration path made
// absolute) and loaded; throws what loadPlannerConfig throws (ConfigError), or std::logic_error if `from` is not in
// the file (a test that edits nothing must not pass by accident).
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include "rotamag/config/coil_config.h"
#include "rotamag/planner/planner_config.h"

namespace rotamag::testing {

inline PlannerConfig loadEditedPlannerYaml(const std::string& dir, const std::string& from, const std::string& to) {
  std::filesystem::create_directories(dir);
  std::ifstream in(configPath("planner.yaml"));
  std::string text((std::istreambuf_iterator<char>(in)), {});
  const std::string cal = "calibration/swimmer1.yaml";
  text.replace(text.find(cal), cal.size(), configPath(cal));
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("test: '" + from + "' is not in planner.yaml");
  text.replace(at, from.size(), to);
  std::ofstream(dir + "/planner.yaml") << text;
  return loadPlannerConfig(dir + "/planner.yaml");
}

}  // namespace rotamag::testing
