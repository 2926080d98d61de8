#pragma once
// JSON calculators of the permanent-magnet rig behind "rotamag solve ..." (seed ch.4 and ch.5): pure functions
// of rotamag::magnet (no DDS, no I/O). SI units, angles in rad, rates in rad/s (frequencies in Hz where named).
// Every position is the device's position relative to the actuator magnet's centre (ch.4 eq 3). Spin senses are
// right-handed. Bad input (missing or unknown field, wrong type, non-finite, zero direction, non-positive
// magnitude) throws std::invalid_argument whose message names the field. docs/cli.md has one example each.
#include <vector>

#include <nlohmann/json.hpp>

namespace rotamag {

// {"moment":[…] (A m^2), "position":[…]} -> {"field":[…] (H, A/m), "flux_density":[…] (B = mu0 H, T)}  (ch.4 eq 3)
nlohmann::json solveDipoleFieldJson(const nlohmann::json& in);

// {"moment": m_a, "device_moment": m_d, "position": p} -> {"force":[…]}: force on the device [N], ch.4 eq 21.
nlohmann::json solveDipoleForceJson(const nlohmann::json& in);

// {"position", "field_axis"} -> {"actuator_axis"} (ch.4 eq 5), or {"position", "actuator_axis"} -> {"field_axis"}
// (eq 6). Exactly one of the two axes must be given.
nlohmann::json solveMagnetAxisJson(const nlohmann::json& in);

// {"field_axis", "actuator_axis", "distance" (optional, default 1)} -> {"kind": "general"|"axial"|"radial",
// "positions": [[…], …]} and, for "radial", "plane_normal" (every position ⟂ it works; positions = []).
// One spin sense (the given actuator_axis); ch.4 eqs 7-13.
nlohmann::json solveMagnetPositionsJson(const nlohmann::json& in);

// {"position", "actuator_axis", "moment_magnitude"} -> {"field_min", "field_max" (A/m), "flux_density_min",
// "flux_density_max" (T)} over one revolution with m_a ⟂ actuator_axis (ch.4 eqs 15, 16 with p̃).
nlohmann::json solveMagnetFieldRangeJson(const nlohmann::json& in);

// {"position", "moment" (the magnet's moment now), "actuator_angular_velocity"} -> {"field_angular_velocity"}:
// the instantaneous angular velocity of the field direction at the device, w_h = h x dh/dt / |h|^2 with
// dh/dt = H (w_a x m_a) / (4 pi |p|^3). For m_a ⟂ w_a its axis is the forward map (eq 6) and its magnitude eq 17;
// for any other moment it is still exact (the field then does not turn about a fixed axis).
nlohmann::json solveMagnetFieldRotationJson(const nlohmann::json& in);

// {"position", "actuator_axis", "moment_magnitude", "device_moment_magnitude", "rotational_drag"}
// -> {"max_actuator_rate"}: ch.4 eq 20, the fastest constant spin with |w_h| <= |w_so| at every instant.
nlohmann::json solveSyncSpeedJson(const nlohmann::json& in);

// {"K", "theta":[…]} -> {"theta_dot":[…], "period" (s), "mean_frequency" (Hz)}: the ch.5 eq 3 spin law.
nlohmann::json solveLateralLawJson(const nlohmann::json& in);

// {"device_moment_magnitude", "actuator_moment_magnitude", "distance", "rotational_drag"} -> {"K"} (ch.5 eq 3).
nlohmann::json solveLateralCoefficientJson(const nlohmann::json& in);

// {"K_hat", "K", "initial_lag", "cycles"} -> {"steady_lag" (asin(K_hat/K), null when K_hat > K), "stepped_out",
// "final_lag" (in [0, 2 pi))}: the device (true coefficient K) driven by the law with K_hat from theta = 0 for
// `cycles` periods of the law (ch.5 eqs 1-3, frame of fig.2, see rotamag/magnet/spin_law.h).
nlohmann::json solveLateralPhaseJson(const nlohmann::json& in);

// The calculators above by command name, for the CLI and its tests.
struct MagnetCalculator {
  const char* name;  // "dipole-field", ...
  const char* help;
  nlohmann::json (*solve)(const nlohmann::json&);
};
const std::vector<MagnetCalculator>& magnetCalculators();

}  // namespace rotamag
