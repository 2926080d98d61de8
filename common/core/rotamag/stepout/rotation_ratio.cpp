#include "rotamag/stepout/rotation_ratio.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "rotamag/stepout/arguments.h"
#include "rotamag/stepout/mean_rotation.h"

namespace rotamag::stepout {

// ch.3 eqs 5 and 7.
double rotationRatio(double field_rate, double stepout_1, double stepout_2) {
  requirePositive("field_rate", field_rate);
  requirePositive("stepout_1", stepout_1);
  requirePositive("stepout_2", stepout_2);
  return meanRotationRate(field_rate, stepout_2) / meanRotationRate(field_rate, stepout_1);
}

// ch.3 eq 6, written without the cancellation of 1 - sqrt(1 - 1/s^2).
double maxRotationRatio(double stepout_ratio) {
  requireFinite("stepout_ratio", stepout_ratio);
  if (!(stepout_ratio >= 1.0)) throw std::invalid_argument("'stepout_ratio' must be >= 1");
  const double s = stepout_ratio;
  return s * (s + std::sqrt((s - 1.0) * (s + 1.0)));
}

// s^2 + s sqrt(s^2 - 1) = R with s = cosh u gives e^{2u} = 2R - 1, so s = cosh(ln(2R - 1) / 2) = R / sqrt(2R - 1).
double stepOutRatioForMaxRatio(double max_ratio) {
  requireFinite("max_ratio", max_ratio);
  if (!(max_ratio >= 1.0)) throw std::invalid_argument("'max_ratio' must be >= 1");
  return max_ratio / std::sqrt(2.0 * max_ratio - 1.0);
}

RotationRatioRange rotationRatioRange(double stepout_1, double stepout_2) {
  requirePositive("stepout_1", stepout_1);
  requirePositive("stepout_2", stepout_2);
  const double s = stepout_2 / stepout_1;
  RotationRatioRange r;
  r.peak_ratio = s >= 1.0 ? maxRotationRatio(s) : 1.0 / maxRotationRatio(1.0 / s);
  r.field_rate_at_peak = std::max(stepout_1, stepout_2);
  r.asymptotic_ratio = s * s;
  return r;
}

}  // namespace rotamag::stepout
