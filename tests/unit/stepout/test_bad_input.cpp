// Bad input to the step-out calculators throws std::invalid_argument naming the argument.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "rotamag/stepout/demagnetization.h"
#include "rotamag/stepout/distance_per_revolution.h"
#include "rotamag/stepout/mean_rotation.h"
#include "rotamag/stepout/permanent_stepout.h"
#include "rotamag/stepout/ratio_inverse.h"
#include "rotamag/stepout/rotation_ratio.h"
#include "rotamag/stepout/soft_stepout.h"

namespace rotamag::stepout {
namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

template <class F>
void expectNamed(F f, const std::string& name) {
  try {
    f();
    ADD_FAILURE() << "no exception for '" << name << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'" + name + "'"), std::string::npos) << e.what();
  }
}

TEST(StepOutBadInput, PermanentStepOut) {
  expectNamed([] { permanentStepOutRate(1e-3, 1e4, -1e-6); }, "rotational_drag");
  expectNamed([] { permanentStepOutRate(1e-3, 0.0, 1e-6); }, "field");
  expectNamed([] { permanentStepOutRate(kNaN, 1e4, 1e-6); }, "moment");
  expectNamed([] { permanentStepOutRate(1e-3, kInf, 1e-6); }, "field");
}

TEST(StepOutBadInput, SoftStepOut) {
  const auto n = prolateDemagnetization(3.0);
  const SoftBody good{1e-15, n.axial, n.radial, 1000.0, 4.85e5};
  expectNamed([&] { softStepOutRate(good, 1e4, -1.0); }, "rotational_drag");
  expectNamed([&] { softStepOutRate(good, 0.0, 1e-18); }, "field");
  expectNamed([&] { softStepOutRate(good, kNaN, 1e-18); }, "field");
  auto with = [&](auto change) {
    SoftBody b = good;
    change(b);
    return b;
  };
  expectNamed([&] { softStepOutRate(with([](SoftBody& b) { b.volume = -1; }), 1e4, 1e-18); }, "volume");
  expectNamed([&] { softStepOutRate(with([](SoftBody& b) { b.susceptibility = kNaN; }), 1e4, 1e-18); },
              "susceptibility");
  expectNamed([&] { softStepOutRate(with([](SoftBody& b) { b.saturation_magnetization = 0; }), 1e4, 1e-18); },
              "saturation_magnetization");
  expectNamed([&] { softStepOutRate(with([](SoftBody& b) { b.n_axial = 0.5; }), 1e4, 1e-18); }, "n_axial");
  expectNamed([&] { softStepOutRate(with([](SoftBody& b) { b.n_radial = 1.5; }), 1e4, 1e-18); }, "n_radial");
  expectNamed([] { prolateDemagnetization(0.5); }, "aspect_ratio");
  expectNamed([] { prolateDemagnetization(kNaN); }, "aspect_ratio");
}

TEST(StepOutBadInput, RatesAndRatios) {
  expectNamed([] { meanRotationRate(-1.0, 1.0); }, "field_rate");
  expectNamed([] { meanRotationRate(1.0, 0.0); }, "stepout_rate");
  expectNamed([] { rotationRatio(kNaN, 1.0, 2.0); }, "field_rate");
  expectNamed([] { rotationRatio(1.0, 1.0, -2.0); }, "stepout_2");
  expectNamed([] { maxRotationRatio(0.9); }, "stepout_ratio");
  expectNamed([] { stepOutRatioForMaxRatio(kNaN); }, "max_ratio");
  expectNamed([] { fieldRatesForRatio(-1.0, 1.0, 2.0); }, "ratio");
  expectNamed([] { fieldRatesForRatio(1.5, kInf, 2.0); }, "stepout_1");
  expectNamed([] { fieldRatesForVelocityRatio(1.5, 1.0, 2.0, 0.0, 1.0); }, "distance_per_revolution_1");
  expectNamed([] { forwardVelocity(1.0, -1e-3); }, "distance_per_revolution");
  expectNamed([] { distancePerRevolution(1e-3, 0.0); }, "field_rate");
}

}  // namespace
}  // namespace rotamag::stepout
