#pragma once
// JSON calculators of step-out differentiation behind "rotamag solve ..." (seed ch.3 eqs 1-7): pure functions
// of rotamag::stepout (no DDS, no I/O). SI units, rates in rad/s, fields |h| in A/m (|B| = mu0 |h|). Bad input
// (missing or unknown field, wrong type, non-finite, out of range) throws std::invalid_argument whose message
// names the field. docs/cli.md has one example each.
#include <vector>

#include <nlohmann/json.hpp>

#include "magnet_solve.h"  // MagnetCalculator: {name, help, solve}

namespace rotamag {

// {"body":"permanent", "moment", "field", "rotational_drag"} or {"body":"soft", "volume", "demagnetization":
// [n_axial, n_radial], "susceptibility", "saturation_magnetization", "field", "rotational_drag"}
// -> {"stepout_frequency"} (rad/s; the soft body's from its maximum torque in that field, plus "regime":
// "below_saturation" | "partly_saturated" | "saturated").
nlohmann::json solveStepOutJson(const nlohmann::json& in);

// {"field_rate":[…], "stepout_frequency"} -> {"mean_rotation_rate":[…]}   (ch.3 eq 5).
nlohmann::json solveMeanRotationJson(const nlohmann::json& in);

// {"stepout_frequencies":[w1, w2], "distance_per_revolution":[k1, k2] (optional, default [1, 1]),
// "field_rate":[…]} -> {"rotation_ratio":[mean 2 / mean 1, …], "velocity_ratio":[(k2 mean 2)/(k1 mean 1), …]}.
nlohmann::json solveVelocityRatioJson(const nlohmann::json& in);

// {"stepout_frequencies":[w1, w2]} (w1 <= w2) -> {"max_rotation_ratio", "field_rate_at_max", "asymptotic_ratio"}
// (eqs 6-7), or {"max_rotation_ratio": R} -> {"stepout_ratio"} (the s whose eq 6 maximum is R).
nlohmann::json solveRatioRangeJson(const nlohmann::json& in);

// {"stepout_frequencies":[w1, w2], "rotation_ratio": R} or {..., "velocity_ratio": V, "distance_per_revolution":
// [k1, k2]} -> {"feasible", "field_rates":[…] (1 or 2), "min_ratio", "max_ratio", "nearest_feasible_ratio",
// "reason" (when infeasible)}. An infeasible request is an answer (exit 0), not an error.
nlohmann::json solveRatioFieldRateJson(const nlohmann::json& in);

const std::vector<MagnetCalculator>& stepOutCalculators();

}  // namespace rotamag
