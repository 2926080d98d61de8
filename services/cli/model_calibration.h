#pragma once
// The planner's calibration computed from a plant device model instead of measured: the same RFT
// resistance the plant simulator integrates (seed ch.2 eqs 15-38), reduced to d11, d22, e11 (eq 40-41),
// the net weight, and the step-out frequency m|B|/c_eff at the given field magnitude.
#include <string>
#include "rotamag/config/device_calibration.h"

namespace rotamag {

DeviceCalibration calibrationFromPlantModel(const std::string& plant_yaml, const std::string& device_id,
                                            double field_magnitude);

}  // namespace rotamag
