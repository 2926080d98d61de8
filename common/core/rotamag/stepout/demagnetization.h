#pragma once
// Demagnetising factors of a prolate spheroid (the ellipsoid that approximates a soft-magnetic body, seed ch.3
// before eq 1), in closed form (Osborn 1945): with aspect ratio r = a/b >= 1 (a: semi-major axis, b: the two
// equal semi-minor axes) and eccentricity e = sqrt(1 - 1/r^2),
//   n_a = (1 - e^2) / e^3 * (atanh(e) - e),   n_r = (1 - n_a) / 2   (n_a + 2 n_r = 1, n_a <= 1/3 <= n_r).
// The sphere (r = 1) gives 1/3 each (series used near r = 1, where the closed form cancels).

namespace rotamag::stepout {

struct DemagnetizationFactors {
  double axial = 1.0 / 3.0;   // n_a, along the major axis
  double radial = 1.0 / 3.0;  // n_r, along each minor axis
};

// aspect_ratio = a / b, finite and >= 1.
DemagnetizationFactors prolateDemagnetization(double aspect_ratio);

}  // namespace rotamag::stepout
