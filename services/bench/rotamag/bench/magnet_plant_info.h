#pragma once
// What the magnet scenario needs to know of the running plant's configuration: the magnet holder's spin axis (the
// plant's rotating_dipole `spin_axis`, in the holder frame: the magnet state's orientation turns it into the
// world spin axis) and which top-level keys it has (a row that needs a lumen names `lumen`).
#include <set>
#include <string>

#include "rotamag/util/types.h"

namespace rotamag::bench {

struct MagnetPlantInfo {
  Vec3 holder_spin_axis = Vec3::UnitX();
  std::set<std::string> keys;         // top-level keys of the plant file
  std::set<std::string> device_files; // devices[].file as written
};

// Throws std::runtime_error naming the file if it cannot be read or has no rotating_dipole field source.
MagnetPlantInfo readMagnetPlantInfo(const std::string& plant_yaml);

}  // namespace rotamag::bench
