#include "rotamag/stepout/apparent_susceptibility.h"

#include <stdexcept>

#include "rotamag/stepout/arguments.h"

namespace rotamag::stepout {

namespace {
void requireFactor(const char* name, double n) {
  requireFinite(name, n);
  if (!(n >= 0.0 && n <= 1.0)) throw std::invalid_argument(std::string("'") + name + "' must be in [0, 1]");
}
}  // namespace

// ch.3 eq 1.
ApparentSusceptibility apparentSusceptibility(double susceptibility, double n_axial, double n_radial) {
  requirePositive("susceptibility", susceptibility);
  requireFactor("n_axial", n_axial);
  requireFactor("n_radial", n_radial);
  return {susceptibility / (1.0 + n_axial * susceptibility), susceptibility / (1.0 + n_radial * susceptibility)};
}

}  // namespace rotamag::stepout
