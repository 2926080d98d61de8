// The `rotamag solve` step-out calculators (services/cli/stepout_solve.h): outputs against the core and the
// seed's ch.3 numbers, and bad requests refused naming the field.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

#include "rotamag/stepout/demagnetization.h"
#include "rotamag/stepout/soft_stepout.h"
#include "rotamag/util/types.h"
#include "stepout_solve.h"

namespace rotamag {
namespace {

using nlohmann::json;
const double kHz = 2 * kPi;

void expectFieldError(json (*solve)(const json&), const json& in, const std::string& field) {
  try {
    solve(in);
    ADD_FAILURE() << "accepted " << in.dump();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(StepOutSolveJson, PermanentAndSoftStepOut) {
  // A ch.3 rolling device: 8 mT and the drag that gives 2.75 Hz.
  const double m = 3.27e-3, h = 8e-3 / kMu0, c = m * 8e-3 / (2.75 * kHz);
  const json p = solveStepOutJson({{"body", "permanent"}, {"moment", m}, {"field", h}, {"rotational_drag", c}});
  EXPECT_NEAR(p["stepout_frequency"].get<double>(), 2.75 * kHz, 1e-9);
  const auto n = stepout::prolateDemagnetization(3.0);
  const stepout::SoftBody b{1e-15, n.axial, n.radial, 1000.0, 4.85e5};
  for (double f : {0.5, 2.0}) {
    const double hs = f * stepout::softSaturatedFieldLimit(b);
    const json s = solveStepOutJson({{"body", "soft"}, {"volume", b.volume}, {"demagnetization", {n.axial, n.radial}},
                                     {"susceptibility", 1000.0}, {"saturation_magnetization", 4.85e5},
                                     {"field", hs}, {"rotational_drag", 1e-18}});
    EXPECT_NEAR(s["stepout_frequency"].get<double>(), stepout::softStepOutRate(b, hs, 1e-18), 1e-6);
    EXPECT_EQ(s["regime"], f > 1 ? "saturated" : "partly_saturated");
  }
  expectFieldError(solveStepOutJson, {{"body", "permanent"}, {"moment", m}, {"field", 0.0}, {"rotational_drag", c}},
                   "'field'");
  expectFieldError(solveStepOutJson, {{"body", "permanent"}, {"moment", m}, {"field", h}, {"rotational_drag", -c}},
                   "'rotational_drag'");
  expectFieldError(solveStepOutJson, {{"body", "permanent"}, {"moment", m}, {"field", h}}, "'rotational_drag'");
  expectFieldError(solveStepOutJson,
                   {{"body", "permanent"}, {"moment", m}, {"field", h}, {"rotational_drag", c}, {"drag", c}}, "drag");
  expectFieldError(solveStepOutJson, {{"body", "rolling"}}, "'body'");
  expectFieldError(solveStepOutJson,
                   {{"body", "soft"}, {"volume", 1e-15}, {"demagnetization", {0.5, 0.25}}, {"susceptibility", 1000.0},
                    {"saturation_magnetization", 4.85e5}, {"field", 1e4}, {"rotational_drag", 1e-18}},
                   "'demagnetization'");
}

TEST(StepOutSolveJson, MeanRotationAndVelocityRatio) {
  const json mr = solveMeanRotationJson({{"field_rate", {1 * kHz, 7 * kHz}}, {"stepout_frequency", 2.75 * kHz}});
  EXPECT_NEAR(mr["mean_rotation_rate"][0].get<double>(), 1 * kHz, 1e-12);
  EXPECT_NEAR(mr["mean_rotation_rate"][1].get<double>(), 7 * kHz - std::sqrt(49 - 2.75 * 2.75) * kHz, 1e-9);
  // Fig. 5: N42 (k = 1.099) and N52 (k = 1): 0.91 at 1 Hz, eq 7 gives 1.90 at 7 Hz.
  const json vr = solveVelocityRatioJson({{"stepout_frequencies", {2.75 * kHz, 3.88 * kHz}},
                                          {"distance_per_revolution", {1.099, 1.0}},
                                          {"field_rate", {1 * kHz, 7 * kHz}}});
  EXPECT_NEAR(vr["velocity_ratio"][0].get<double>(), 0.91, 0.001);
  EXPECT_NEAR(vr["rotation_ratio"][1].get<double>(), 2.086, 0.001);
  EXPECT_NEAR(vr["velocity_ratio"][1].get<double>(), 1.898, 0.001);
  expectFieldError(solveMeanRotationJson, {{"field_rate", {1.0, -1.0}}, {"stepout_frequency", 1.0}}, "field_rate[1]");
  expectFieldError(solveVelocityRatioJson, {{"stepout_frequencies", {1.0}}, {"field_rate", {1.0}}},
                   "'stepout_frequencies'");
}

TEST(StepOutSolveJson, RatioRangeAndItsInverse) {
  const json rr = solveRatioRangeJson({{"stepout_frequencies", {2.75 * kHz, 3.88 * kHz}}});
  EXPECT_NEAR(rr["max_rotation_ratio"].get<double>(), 3.38, 0.02);
  EXPECT_NEAR(rr["field_rate_at_max"].get<double>(), 3.88 * kHz, 1e-12);
  EXPECT_NEAR(rr["asymptotic_ratio"].get<double>(), 1.99, 0.005);
  const json s = solveRatioRangeJson({{"max_rotation_ratio", rr["max_rotation_ratio"]}});
  EXPECT_NEAR(s["stepout_ratio"].get<double>(), 3.88 / 2.75, 1e-9);
  expectFieldError(solveRatioRangeJson, {{"stepout_frequencies", {3.0, 2.0}}}, "'stepout_frequencies'");
  expectFieldError(solveRatioRangeJson, {{"max_rotation_ratio", 0.5}}, "'max_rotation_ratio'");
  // A requested velocity ratio of 1.5 for the rolling devices, and one out of reach.
  const json ok = solveRatioFieldRateJson({{"stepout_frequencies", {2.75 * kHz, 3.88 * kHz}},
                                           {"velocity_ratio", 1.5}, {"distance_per_revolution", {1.099, 1.0}}});
  ASSERT_TRUE(ok["feasible"].get<bool>());
  ASSERT_EQ(ok["field_rates"].size(), 1u);
  const json back = solveVelocityRatioJson({{"stepout_frequencies", {2.75 * kHz, 3.88 * kHz}},
                                            {"distance_per_revolution", {1.099, 1.0}},
                                            {"field_rate", ok["field_rates"]}});
  EXPECT_NEAR(back["velocity_ratio"][0].get<double>(), 1.5, 1e-9);
  const json no = solveRatioFieldRateJson({{"stepout_frequencies", {2.75 * kHz, 3.88 * kHz}}, {"rotation_ratio", 5.0}});
  EXPECT_FALSE(no["feasible"].get<bool>());
  EXPECT_NEAR(no["nearest_feasible_ratio"].get<double>(), rr["max_rotation_ratio"].get<double>(), 1e-12);
  EXPECT_TRUE(no.contains("reason"));
  expectFieldError(solveRatioFieldRateJson, {{"stepout_frequencies", {1.0, 2.0}}}, "'rotation_ratio'");
}

TEST(StepOutSolveJson, EveryCalculatorNamedOnceAndRefusesAnEmptyRequest) {
  // Names must not collide with the magnet rig's (both lists become `rotamag solve` subcommands).
  std::set<std::string> names;
  for (const MagnetCalculator& c : magnetCalculators()) names.insert(c.name);
  for (const MagnetCalculator& c : stepOutCalculators()) {
    EXPECT_TRUE(names.insert(c.name).second) << c.name;
    try {
      c.solve(json::object());
      ADD_FAILURE() << c.name << " accepted {}";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("field"), std::string::npos) << c.name << ": " << e.what();
    }
  }
  for (const char* n : {"stepout", "mean-rotation", "velocity-ratio", "ratio-range", "ratio-field-rate"})
    EXPECT_EQ(names.count(n), 1u) << n;
}

}  // namespace
}  // namespace rotamag
