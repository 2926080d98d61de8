#pragma once
// Apparent susceptibility of a soft-magnetic ellipsoid in its principal frame (seed ch.3 eq 1):
//   X = diag(chi / (1 + n_a chi), chi / (1 + n_r chi), chi / (1 + n_r chi)),  m ≈ v X h  below saturation.
// The 1-DOF model of ch.3 needs only the plane of the major axis and one minor axis: (axial, radial).

namespace rotamag::stepout {

struct ApparentSusceptibility {
  double axial = 0.0;   // chi / (1 + n_a chi)
  double radial = 0.0;  // chi / (1 + n_r chi)
};

// ch.3 eq 1. susceptibility chi > 0; 0 <= n_axial, n_radial <= 1.
ApparentSusceptibility apparentSusceptibility(double susceptibility, double n_axial, double n_radial);

}  // namespace rotamag::stepout
