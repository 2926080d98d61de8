#pragma once
// The magnet bench's summary: a Markdown table (printed, summary.md) and the same numbers as JSON (summary.json).
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "rotamag/bench/magnet_metrics.h"
#include "rotamag/bench/magnet_scenario.h"

namespace rotamag::bench {

struct MagnetRunInfo {
  std::string scenario_file;
  std::string plant_config;
  std::string poses;                   // where the planner's device poses came from (localization or relay)
  std::string outcome = "completed";
  std::map<std::string, uint64_t> counts;
  std::string picture;
  std::vector<std::string> files;
};

std::string formatMagnetTable(const std::vector<MagnetRowMetrics>& rows);
std::string formatMagnetSummaryMarkdown(const MagnetScenario& sc, const MagnetRunInfo& info,
                                        const std::vector<MagnetRowMetrics>& rows);
nlohmann::json magnetSummaryJson(const MagnetScenario& sc, const MagnetRunInfo& info,
                                 const std::vector<MagnetRowMetrics>& rows);

}  // namespace rotamag::bench
