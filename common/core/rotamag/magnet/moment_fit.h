#pragma once
// Least-squares fit of a point-dipole moment to field samples (seed ch.4 sec. III: |m_a| = 12.7 A m^2 from
// axial samples 30-140 mm, R^2 = 0.999), and the seed's actuator magnet.
#include <cstddef>

#include "rotamag/util/types.h"

namespace rotamag::magnet {

// Seed actuator: 25.4 mm dia x 25.4 mm N42 NdFeB cylinder, diametrically magnetised (ch.4 sec. III).
constexpr double kSeedActuatorDiameter = 0.0254;  // [m]
constexpr double kSeedActuatorLength = 0.0254;    // [m]
constexpr double kSeedActuatorMoment = 12.7;      // [A m^2], ch.4 fit (ch.5 prints 12.6)

// Nominal moment of a uniformly magnetised cylinder: |m| = Br V / mu0 [A m^2], Br [T].
double cylinderMomentFromRemanence(double br, double diameter, double length);

struct MomentFit {
  Vec3 moment = Vec3::Zero();  // fitted moment [A m^2] (for the magnitude fits: magnitude * direction)
  double magnitude = 0.0;      // [A m^2]
  double r_squared = 0.0;      // 1 - SS_res / SS_tot (SS_tot about the per-component mean)
  bool ok = false;             // false if the normal equations are singular / too few samples
};

// Full moment vector, linear least squares on B_i = mu0 / (4 pi |p_i|^3) H(p̂_i) m  (ch.4 eq 3).
// positions: sample positions relative to the magnet centre [m]; fields_b: measured B [T].
MomentFit fitDipoleMoment(const Vec3* positions, const Vec3* fields_b, std::size_t n);

// Magnitude only, with the moment direction known (unit): |m| = Σ g_i·B_i / Σ g_i·g_i, g_i = B_i(m̂).
MomentFit fitDipoleMomentMagnitude(const Vec3* positions, const Vec3* fields_b, std::size_t n,
                                   const Vec3& direction);

// Magnitude from scalar field readings |B_i| [T] at distances r_i [m] along one line through the centre:
// |B| = k mu0 |m| / (4 pi r^3), k = 1 on the spin axis (axial position, m ⟂ line), k = 2 along the moment.
MomentFit fitMomentFromLineMagnitudes(const double* distances, const double* b_magnitudes, std::size_t n,
                                      double k = 1.0);

}  // namespace rotamag::magnet
