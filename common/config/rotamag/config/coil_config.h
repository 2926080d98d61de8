#pragma once
// Coil-system configuration (deploy/config/coils.yaml): geometry and electrical data of each Helmholtz pair,
// the calibration (field per ampere at the workspace centre, from gaussmeter readings or from the coil model),
// and the amplifier limits. Validated on load; errors name the file, the key and the reason.
#include <array>
#include <stdexcept>
#include <string>
#include "rotamag/control/field_allocation.h"
#include "rotamag/magnetics/coil_system.h"
#include "rotamag/util/config_error.h"

namespace rotamag {

struct AmplifierLimits {
  double continuous_current = 8.0;  // [A] (AMC S16A8, seed ch.2 sec.4.1)
  double peak_current = 16.0;       // [A]
  double supply_voltage = 48.0;     // [V]
  double voltage_headroom = 2.0;    // [V] kept free for the amplifier's own current loop
};

struct CoilConfig {
  CoilSystem system = CoilSystem::seedTable1();
  Mat3 field_per_amp = Mat3::Zero();        // column c: field per ampere of channel c at the centre [T/A]
  bool calibration_from_model = true;       // true when field_per_amp came from the coil model
  std::array<AmplifierLimits, 3> amplifiers{};

  // Allocation limits per channel (continuous current, supply - headroom, pair R and L).
  std::array<ChannelLimits, 3> channelLimits() const;
};

CoilConfig loadCoilConfig(const std::string& path);
CoilConfig defaultCoilConfig();   // seed Table 1, model calibration, S16A8 limits, 48 V supply

// ROTAMAG_CONFIG_DIR if set, else <source>/deploy/config; joined with `relative`.
std::string configPath(const std::string& relative);

}  // namespace rotamag
