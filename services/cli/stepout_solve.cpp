// JSON calculators of step-out differentiation (seed ch.3 eqs 1-7). See stepout_solve.h.
#include "stepout_solve.h"

#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>

#include "json_fields.h"
#include "rotamag/stepout/distance_per_revolution.h"
#include "rotamag/stepout/mean_rotation.h"
#include "rotamag/stepout/permanent_stepout.h"
#include "rotamag/stepout/ratio_inverse.h"
#include "rotamag/stepout/rotation_ratio.h"
#include "rotamag/stepout/soft_stepout.h"

namespace rotamag {

using nlohmann::json;
using namespace json_fields;

namespace {

constexpr std::size_t kMaxRates = 100000;

[[noreturn]] void bad(const std::string& field, const std::string& why) {
  throw std::invalid_argument("field '" + field + "' " + why);
}

// An array of exactly two numbers > 0.
std::pair<double, double> positivePair(const json& in, const char* field) {
  const std::vector<double> v = numbers(in, field, 2);
  if (v.size() != 2) bad(field, "must be an array of 2 numbers");
  for (std::size_t i = 0; i < 2; ++i)
    if (!(v[i] > 0.0)) bad(std::string(field) + "[" + std::to_string(i) + "]", "must be > 0");
  return {v[0], v[1]};
}

std::vector<double> fieldRates(const json& in) {
  std::vector<double> r = numbers(in, "field_rate", kMaxRates);
  for (std::size_t i = 0; i < r.size(); ++i)
    if (!(r[i] > 0.0)) bad("field_rate[" + std::to_string(i) + "]", "must be > 0");
  return r;
}

}  // namespace

// ch.3 eqs 3 and 4 (soft: maximum torque of the capped-magnetisation ellipsoid, rotamag/stepout/soft_stepout.h).
json solveStepOutJson(const json& in) {
  if (!in.is_object()) throw std::invalid_argument("input must be a JSON object");
  const auto body = in.find("body");
  if (body == in.end()) throw std::invalid_argument("missing field 'body' (\"permanent\" or \"soft\")");
  if (!body->is_string()) bad("body", "must be \"permanent\" or \"soft\"");
  const std::string kind = body->get<std::string>();
  if (kind == "permanent") {
    requireObject(in, {"body", "moment", "field", "rotational_drag"});
    const double m = positive(in, "moment"), h = positive(in, "field"), c = positive(in, "rotational_drag");
    return {{"stepout_frequency", stepout::permanentStepOutRate(m, h, c)}};
  }
  if (kind != "soft") bad("body", "must be \"permanent\" or \"soft\" (got \"" + kind + "\")");
  requireObject(in, {"body", "volume", "demagnetization", "susceptibility", "saturation_magnetization", "field",
                     "rotational_drag"});
  stepout::SoftBody b;
  b.volume = positive(in, "volume");
  const std::vector<double> n = numbers(in, "demagnetization", 2);
  if (n.size() != 2) bad("demagnetization", "must be an array of 2 numbers [n_axial, n_radial]");
  b.n_axial = n[0];
  b.n_radial = n[1];
  b.susceptibility = positive(in, "susceptibility");
  b.saturation_magnetization = positive(in, "saturation_magnetization");
  const double h = positive(in, "field"), c = positive(in, "rotational_drag");
  try {
    b.validate();
  } catch (const std::invalid_argument& e) {
    bad("demagnetization", std::string("is not a prolate body's: ") + e.what());
  }
  const char* regime = h <= stepout::softLinearFieldLimit(b)      ? "below_saturation"
                       : h >= stepout::softSaturatedFieldLimit(b) ? "saturated"
                                                                  : "partly_saturated";
  return {{"stepout_frequency", stepout::softStepOutRate(b, h, c)}, {"regime", regime}};
}

// ch.3 eq 5.
json solveMeanRotationJson(const json& in) {
  requireObject(in, {"field_rate", "stepout_frequency"});
  const double so = positive(in, "stepout_frequency");
  json out = json::array();
  for (double r : fieldRates(in)) out.push_back(stepout::meanRotationRate(r, so));
  return {{"mean_rotation_rate", out}};
}

// ch.3 eqs 5-7 and each device's distance per revolution.
json solveVelocityRatioJson(const json& in) {
  requireObject(in, {"stepout_frequencies", "distance_per_revolution", "field_rate"});
  const auto [w1, w2] = positivePair(in, "stepout_frequencies");
  double k1 = 1.0, k2 = 1.0;
  if (in.contains("distance_per_revolution")) std::tie(k1, k2) = positivePair(in, "distance_per_revolution");
  json rot = json::array(), vel = json::array();
  for (double r : fieldRates(in)) {
    rot.push_back(stepout::rotationRatio(r, w1, w2));
    vel.push_back(stepout::velocityRatio(r, w1, w2, k1, k2));
  }
  return {{"rotation_ratio", rot}, {"velocity_ratio", vel}};
}

// ch.3 eqs 6-7, and the inverse of eq 6.
json solveRatioRangeJson(const json& in) {
  const bool has_w = in.is_object() && in.contains("stepout_frequencies");
  const bool has_r = in.is_object() && in.contains("max_rotation_ratio");
  if (in.is_object() && has_w == has_r)
    throw std::invalid_argument(std::string("fields 'stepout_frequencies', 'max_rotation_ratio': give exactly one (") +
                                (has_w ? "both" : "neither") + " given)");
  if (has_r) {
    requireObject(in, {"max_rotation_ratio"});
    const double r = number(in, "max_rotation_ratio");
    if (!(r >= 1.0)) bad("max_rotation_ratio", "must be >= 1");
    return {{"stepout_ratio", stepout::stepOutRatioForMaxRatio(r)}};
  }
  requireObject(in, {"stepout_frequencies"});
  const auto [w1, w2] = positivePair(in, "stepout_frequencies");
  if (w2 < w1)
    bad("stepout_frequencies", "must be [w1, w2] with w1 <= w2 (the ratio is body 2 / body 1 and peaks above 1; "
                               "swap them for the reciprocal)");
  const stepout::RotationRatioRange r = stepout::rotationRatioRange(w1, w2);
  return {{"max_rotation_ratio", r.peak_ratio}, {"field_rate_at_max", r.field_rate_at_peak},
          {"asymptotic_ratio", r.asymptotic_ratio}};
}

// Inverse of ch.3 eqs 5-7.
json solveRatioFieldRateJson(const json& in) {
  requireObject(in, {"stepout_frequencies", "rotation_ratio", "velocity_ratio", "distance_per_revolution"});
  const bool has_r = in.contains("rotation_ratio"), has_v = in.contains("velocity_ratio");
  if (has_r == has_v)
    throw std::invalid_argument(std::string("fields 'rotation_ratio', 'velocity_ratio': give exactly one (") +
                                (has_r ? "both" : "neither") + " given)");
  const auto [w1, w2] = positivePair(in, "stepout_frequencies");
  stepout::RatioFieldRates res;
  if (has_r) {
    if (in.contains("distance_per_revolution"))
      bad("distance_per_revolution", "goes with 'velocity_ratio', not 'rotation_ratio'");
    res = stepout::fieldRatesForRatio(positive(in, "rotation_ratio"), w1, w2);
  } else {
    double k1 = 1.0, k2 = 1.0;
    if (in.contains("distance_per_revolution")) std::tie(k1, k2) = positivePair(in, "distance_per_revolution");
    res = stepout::fieldRatesForVelocityRatio(positive(in, "velocity_ratio"), w1, w2, k1, k2);
  }
  json out = {{"feasible", res.feasible},
              {"field_rates", res.field_rates},
              {"min_ratio", res.min_ratio},
              {"max_ratio", res.max_ratio},
              {"nearest_feasible_ratio", res.nearest_feasible_ratio}};
  if (!res.feasible) out["reason"] = res.reason;
  return out;
}

const std::vector<MagnetCalculator>& stepOutCalculators() {
  static const std::vector<MagnetCalculator> calcs{
      {"stepout", "seed ch.3 eqs 3-4: step-out rate of a permanent or soft-magnetic body", solveStepOutJson},
      {"mean-rotation", "seed ch.3 eq 5: mean rotation rate vs field rate", solveMeanRotationJson},
      {"velocity-ratio", "seed ch.3 eqs 5-7: rotation and forward-velocity ratios of two bodies",
       solveVelocityRatioJson},
      {"ratio-range", "seed ch.3 eqs 6-7: peak and asymptote of the rotation ratio, or s for a peak",
       solveRatioRangeJson},
      {"ratio-field-rate", "seed ch.3 eqs 5-7 inverted: field rates for a requested ratio, or why none",
       solveRatioFieldRateJson},
  };
  return calcs;
}

}  // namespace rotamag
