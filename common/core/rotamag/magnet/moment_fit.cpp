#include "rotamag/magnet/moment_fit.h"

#include <Eigen/Dense>
#include <cmath>

#include "rotamag/magnet/dipole_field.h"

namespace rotamag::magnet {

double cylinderMomentFromRemanence(double br, double diameter, double length) {
  return br * kPi * 0.25 * diameter * diameter * length / kMu0;
}

namespace {

// R^2 for vector samples: residual vs the per-component mean of the data.
double rSquared(const Vec3* pos, const Vec3* b, std::size_t n, const Vec3& m) {
  Vec3 mean = Vec3::Zero();
  for (std::size_t i = 0; i < n; ++i) mean += b[i];
  mean /= static_cast<double>(n);
  double ss_res = 0.0, ss_tot = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    ss_res += (b[i] - dipoleFieldB(m, pos[i])).squaredNorm();
    ss_tot += (b[i] - mean).squaredNorm();
  }
  return ss_tot > 0.0 ? 1.0 - ss_res / ss_tot : 0.0;
}

// B = G m with G = mu0 / (4 pi r^3) H(p̂)  (ch.4 eq 3).
Mat3 fieldPerMoment(const Vec3& p) {
  const double r = p.norm();
  return kMu0 / (4.0 * kPi * r * r * r) * dipoleMatrix(p);
}

}  // namespace

// ch.4 eq 3, linear least squares.
MomentFit fitDipoleMoment(const Vec3* positions, const Vec3* fields_b, std::size_t n) {
  MomentFit out;
  if (n == 0) return out;
  Mat3 a = Mat3::Zero();
  Vec3 rhs = Vec3::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const Mat3 g = fieldPerMoment(positions[i]);
    a += g.transpose() * g;
    rhs += g.transpose() * fields_b[i];
  }
  Eigen::LDLT<Mat3> ldlt(a);
  // Samples on one line through the centre still determine m (H is invertible), so a is SPD for n >= 1.
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive() || a.trace() <= 0.0) return out;
  out.moment = ldlt.solve(rhs);
  out.magnitude = out.moment.norm();
  out.r_squared = rSquared(positions, fields_b, n, out.moment);
  out.ok = true;
  return out;
}

MomentFit fitDipoleMomentMagnitude(const Vec3* positions, const Vec3* fields_b, std::size_t n,
                                   const Vec3& direction) {
  MomentFit out;
  const Vec3 u = direction.normalized();
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 g = fieldPerMoment(positions[i]) * u;
    num += g.dot(fields_b[i]);
    den += g.dot(g);
  }
  if (den <= 0.0) return out;
  out.magnitude = num / den;
  out.moment = out.magnitude * u;
  out.r_squared = rSquared(positions, fields_b, n, out.moment);
  out.ok = true;
  return out;
}

MomentFit fitMomentFromLineMagnitudes(const double* distances, const double* b_magnitudes, std::size_t n,
                                      double k) {
  MomentFit out;
  double num = 0.0, den = 0.0, mean = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = distances[i];
    const double g = k * kMu0 / (4.0 * kPi * r * r * r);
    num += g * b_magnitudes[i];
    den += g * g;
    mean += b_magnitudes[i];
  }
  if (n == 0 || den <= 0.0) return out;
  mean /= static_cast<double>(n);
  out.magnitude = num / den;
  double ss_res = 0.0, ss_tot = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = distances[i];
    const double model = k * kMu0 * out.magnitude / (4.0 * kPi * r * r * r);
    ss_res += (b_magnitudes[i] - model) * (b_magnitudes[i] - model);
    ss_tot += (b_magnitudes[i] - mean) * (b_magnitudes[i] - mean);
  }
  out.r_squared = ss_tot > 0.0 ? 1.0 - ss_res / ss_tot : 0.0;
  out.ok = true;
  return out;
}

}  // namespace rotamag::magnet
