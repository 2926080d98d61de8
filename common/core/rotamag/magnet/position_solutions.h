#pragma once
// Device positions (relative to the magnet) at which the field rotates about a desired axis w_h while the
// magnet spins about a fixed axis w_a (seed ch.4 eqs 7-13, fig.2).
#include <array>

#include "rotamag/util/types.h"

namespace rotamag::magnet {

enum class PositionKind {
  kGeneral,  // two opposite positions ±p̂ (eq 13)
  kAxial,    // w_h = w_a: p̂ = ±w_a (two positions on the spin axis)
  kRadial,   // w_h = -w_a: every p̂ ⟂ w_a works; positions empty, plane_normal = w_a
};

struct PositionSolution {
  PositionKind kind = PositionKind::kGeneral;
  std::array<Vec3, 2> positions{Vec3::Zero(), Vec3::Zero()};  // [0] = +p̂ (gamma >= 0), [1] = -p̂, scaled
  int count = 0;                                                // 2, or 0 for kRadial
  Vec3 plane_normal = Vec3::Zero();                             // kRadial only: unit normal (= w_a)
  Vec3 actuator_axis = Vec3::Zero();                            // the (unit) spin axis these belong to
  double gamma_sq = 0.0;                                        // gamma^2 = (p̂·w_h)^2, eq 11
};

// One spin sense: the magnet spins right-handed about w_a. distance scales the unit directions [m].
// |w_h × w_a| <= degenerate_tol is treated as the axial (rho > 0) or radial (rho < 0) case.
// ch.4 eqs 7-13.
PositionSolution solvePositions(const Vec3& w_h, const Vec3& w_a, double distance,
                                double degenerate_tol = 1e-12);

// Both spin senses: [0] for +w_a, [1] for -w_a (up to four positions, fig.2(b)).
std::array<PositionSolution, 2> solvePositionsReversible(const Vec3& w_h, const Vec3& w_a, double distance,
                                                         double degenerate_tol = 1e-12);

// gamma^2 of eq 11 given rho = w_h·w_a (eqs 9-11, evaluated without cancellation).
double positionGammaSquared(double rho);

}  // namespace rotamag::magnet
