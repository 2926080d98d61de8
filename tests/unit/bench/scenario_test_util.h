#pragma once
// Shared by the bench's scenario tests: the ScenarioError text a YAML scenario gives ("" if it parses).
#include <string>

#include "rotamag/bench/scenario.h"

namespace rotamag::bench::testing {

inline std::string errorOf(const std::string& yaml) {
  try {
    parseScenario(yaml, "s.yaml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

}  // namespace rotamag::bench::testing
