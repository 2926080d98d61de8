#include "rotamag/magnet/position_solutions.h"

#include <algorithm>
#include <cmath>

namespace rotamag::magnet {

namespace {

// Roots of eq 8 for u = gamma^2; s = 1 - rho^2 passed separately for accuracy near |rho| = 1.
// gp = gamma_+^2 (eq 9), gm = gamma_-^2 (eq 10) from the product of roots gp * gm = (1 - rho^2)/9.
void gammaRoots(double rho, double s, double& gp, double& gm) {
  const double r2 = rho * rho;
  gp = (2.0 + r2 + std::abs(rho) * std::sqrt(8.0 + r2)) / 6.0;  // eq 9, no cancellation
  gm = s / (9.0 * gp);                                          // eq 10 via Vieta
}

}  // namespace

// ch.4 eqs 9-11.
double positionGammaSquared(double rho) {
  rho = std::clamp(rho, -1.0, 1.0);
  double gp, gm;
  gammaRoots(rho, 1.0 - rho * rho, gp, gm);
  return rho >= 0.0 ? gp : gm;
}

// ch.4 eqs 7-13.
PositionSolution solvePositions(const Vec3& w_h_in, const Vec3& w_a_in, double distance, double degenerate_tol) {
  PositionSolution out;
  const Vec3 w_h = w_h_in.normalized();
  const Vec3 w_a = w_a_in.normalized();
  out.actuator_axis = w_a;
  const double rho = w_h.dot(w_a);  // eq 7
  const Vec3 perp = w_a - rho * w_h;  // (I - w_h w_h^T) w_a, eq 12 numerator
  const double perp_norm = w_h.cross(w_a).norm();
  if (perp_norm <= degenerate_tol) {
    if (rho > 0.0) {  // w_h = w_a: axial positions, gamma^2 = 1
      out.kind = PositionKind::kAxial;
      out.gamma_sq = 1.0;
      out.positions[0] = distance * w_a;
      out.positions[1] = -distance * w_a;
      out.count = 2;
    } else {  // w_h = -w_a: the radial plane, gamma^2 = 0
      out.kind = PositionKind::kRadial;
      out.gamma_sq = 0.0;
      out.plane_normal = w_a;
      out.count = 0;
    }
    return out;
  }
  const double s = perp_norm * perp_norm;  // 1 - rho^2
  double gp, gm;
  gammaRoots(rho, s, gp, gm);
  // eq 11, and 1 - gamma^2 without cancellation: roots of eq 8 in v = 1 - gamma^2 have product 4(1 - rho^2)/9.
  double g2, one_minus_g2;
  if (rho >= 0.0) {
    g2 = gp;
    one_minus_g2 = 4.0 * s / (9.0 * (1.0 - gm));
  } else {
    g2 = gm;
    one_minus_g2 = 1.0 - gm;
  }
  const Vec3 w_perp = perp / perp.norm();  // eq 12
  const Vec3 plus = std::sqrt(g2) * w_h + std::sqrt(one_minus_g2) * w_perp;  // eq 13
  out.kind = PositionKind::kGeneral;
  out.gamma_sq = g2;
  out.positions[0] = distance * plus;
  out.positions[1] = -distance * plus;
  out.count = 2;
  return out;
}

std::array<PositionSolution, 2> solvePositionsReversible(const Vec3& w_h, const Vec3& w_a, double distance,
                                                         double degenerate_tol) {
  return {solvePositions(w_h, w_a, distance, degenerate_tol), solvePositions(w_h, -w_a, distance, degenerate_tol)};
}

}  // namespace rotamag::magnet
