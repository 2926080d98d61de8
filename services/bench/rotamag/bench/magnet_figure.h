#pragma once
// The magnet bench's picture (bench.png): one top view (x-y, mm, equal scale) per table row — the device's path
// and the magnet's over the row's segment (thin) and its window (thick), the commanded device path (dashed) and
// the magnet's height along its path written at its ends — like ch.4 figs 7 and 8's top views; a skipped row's
// panel says why.
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "rotamag/bench/magnet_metrics.h"
#include "rotamag/bench/magnet_recording.h"
#include "rotamag/bench/magnet_scenario.h"

namespace rotamag::bench {

cv::Mat renderMagnetFigure(const MagnetScenario& sc, const MagnetRecording& rec, const std::vector<MagnetRowMetrics>& rows,
                           const std::vector<Vec3>& device_starts);
bool writeMagnetFigure(const std::string& path, const MagnetScenario& sc, const MagnetRecording& rec,
                       const std::vector<MagnetRowMetrics>& rows, const std::vector<Vec3>& device_starts);

}  // namespace rotamag::bench
