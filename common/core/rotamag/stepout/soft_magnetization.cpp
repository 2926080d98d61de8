#include "rotamag/stepout/soft_magnetization.h"

#include <cmath>

#include "rotamag/stepout/arguments.h"
#include "rotamag/util/types.h"

namespace rotamag::stepout {

SoftMagnetization softMagnetization(const SoftBody& body, double field, double alpha) {
  body.validate();
  requireNonNegative("field", field);
  requireFinite("alpha", alpha);
  const double hx = field * std::cos(alpha), hy = field * std::sin(alpha);
  const double inv_chi = 1.0 / body.susceptibility;
  const double ka = inv_chi + body.n_axial, kr = inv_chi + body.n_radial;  // 1/X_a, 1/X_r (eq 1)
  const double ms = body.saturation_magnetization;
  SoftMagnetization m{hx / ka, hy / kr, false};
  if (m.axial * m.axial + m.radial * m.radial <= ms * ms) return m;  // eq 1 holds
  // |M(lambda)| falls monotonically from > M_s at 0 to <= M_s at lambda = |h| / M_s: bisect.
  auto norm2 = [&](double lambda) {
    const double x = hx / (ka + lambda), y = hy / (kr + lambda);
    return x * x + y * y;
  };
  double lo = 0.0, hi = field / ms;
  for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (norm2(mid) > ms * ms ? lo : hi) = mid;
  }
  const double lambda = 0.5 * (lo + hi);
  m.axial = hx / (ka + lambda);
  m.radial = hy / (kr + lambda);
  // Put it exactly on the sphere (the bisection leaves a relative error ~1e-15).
  const double scale = ms / std::hypot(m.axial, m.radial);
  m.axial *= scale;
  m.radial *= scale;
  m.saturated = true;
  return m;
}

double softMagneticTorque(const SoftBody& body, double field, double alpha) {
  const SoftMagnetization m = softMagnetization(body, field, alpha);
  return kMu0 * body.volume * (body.n_radial - body.n_axial) * m.axial * m.radial;
}

}  // namespace rotamag::stepout
