#include "rotamag/stepout/soft_body.h"

#include <stdexcept>

#include "rotamag/stepout/arguments.h"

namespace rotamag::stepout {

void SoftBody::validate() const {
  requirePositive("volume", volume);
  requirePositive("susceptibility", susceptibility);
  requirePositive("saturation_magnetization", saturation_magnetization);
  requireFinite("n_axial", n_axial);
  requireFinite("n_radial", n_radial);
  if (!(n_axial >= 0.0)) throw std::invalid_argument("'n_axial' must be >= 0");
  if (!(n_radial <= 1.0)) throw std::invalid_argument("'n_radial' must be <= 1");
  // Shape anisotropy is what turns the body: without n_a < n_r there is no easy axis to drag (ch.3 eq 4).
  if (!(n_axial < n_radial)) throw std::invalid_argument("'n_axial' must be < 'n_radial' (prolate body)");
}

}  // namespace rotamag::stepout
