#include "rotamag/stepout/mean_rotation.h"

#include <cmath>

#include "rotamag/stepout/arguments.h"

namespace rotamag::stepout {

// ch.3 eq 5.
double meanRotationRate(double field_rate, double stepout_rate) {
  requireNonNegative("field_rate", field_rate);
  requirePositive("stepout_rate", stepout_rate);
  if (field_rate <= stepout_rate) return field_rate;
  const double root = std::sqrt((field_rate - stepout_rate) * (field_rate + stepout_rate));
  return stepout_rate * stepout_rate / (field_rate + root);
}

}  // namespace rotamag::stepout
