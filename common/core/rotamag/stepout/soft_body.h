#pragma once
// A soft-magnetic body approximated as an ellipsoid (seed ch.3 before eq 1): volume, demagnetising factors
// along its major axis (n_a) and its minor axes (n_r, n_a < n_r), intrinsic susceptibility chi and saturation
// magnetisation M_s [A/m]. validated() throws std::invalid_argument naming the bad field.

namespace rotamag::stepout {

struct SoftBody {
  double volume = 0.0;                    // v [m^3]
  double n_axial = 0.0;                   // n_a
  double n_radial = 0.0;                  // n_r
  double susceptibility = 0.0;            // chi (intrinsic, of the material)
  double saturation_magnetization = 0.0;  // M_s [A/m]

  // Throws if volume, chi or M_s are not finite and > 0, or unless 0 <= n_a < n_r <= 1.
  void validate() const;
};

}  // namespace rotamag::stepout
