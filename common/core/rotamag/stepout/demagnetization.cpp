#include "rotamag/stepout/demagnetization.h"

#include <cmath>
#include <stdexcept>

#include "rotamag/stepout/arguments.h"

namespace rotamag::stepout {

DemagnetizationFactors prolateDemagnetization(double aspect_ratio) {
  requireFinite("aspect_ratio", aspect_ratio);
  if (!(aspect_ratio >= 1.0)) throw std::invalid_argument("'aspect_ratio' must be >= 1 (prolate: a >= b)");
  const double e2 = 1.0 - 1.0 / (aspect_ratio * aspect_ratio);
  DemagnetizationFactors n;
  if (e2 < 1e-4) {
    // (1 - e^2)/e^3 (atanh e - e) = (1 - e^2)(1/3 + e^2/5 + e^4/7 + e^6/9 + ...): the closed form loses digits
    // to cancellation near the sphere; four terms are exact to < 1e-16 here.
    n.axial = (1.0 - e2) * (1.0 / 3.0 + e2 * (1.0 / 5.0 + e2 * (1.0 / 7.0 + e2 / 9.0)));
  } else {
    const double e = std::sqrt(e2);
    n.axial = (1.0 - e2) / (e2 * e) * (std::atanh(e) - e);
  }
  n.radial = 0.5 * (1.0 - n.axial);
  return n;
}

}  // namespace rotamag::stepout
