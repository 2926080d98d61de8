// Velocity control with gravity compensation (seed ch.2 sec.3, eqs 39-60).
#include "rotamag/control/velocity_control.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace rotamag {

namespace {

void requireFinite(const Vec3& v, const char* what) {
  if (!v.allFinite()) throw std::invalid_argument(std::string(what) + " must be finite");
}

void requireFinite(double x, const char* what) {
  if (!std::isfinite(x)) throw std::invalid_argument(std::string(what) + " must be finite");
}

void validateMobility(const HelicalMobility& m) {
  requireFinite(m.d11, "mobility d11");
  requireFinite(m.d22, "mobility d22");
  requireFinite(m.e11, "mobility e11");
  if (m.d11 <= 0) throw std::invalid_argument("mobility d11 must be > 0");
  if (m.d22 <= 0) throw std::invalid_argument("mobility d22 must be > 0");
  if (m.e11 <= 0) throw std::invalid_argument("mobility e11 must be > 0 (right-handed helix, b11 < 0)");
}

// Unit "downward" direction; zero only when allowed (weight 0).
Vec3 validatedGravityUnit(const Vec3& gravity_direction, double weight) {
  requireFinite(gravity_direction, "gravity direction");
  requireFinite(weight, "weight");
  if (weight < 0) throw std::invalid_argument("weight must be >= 0");
  const double gn = gravity_direction.norm();
  if (gn == 0) {
    if (weight > 0) throw std::invalid_argument("gravity direction must be nonzero when weight > 0");
    return Vec3::Zero();
  }
  return gravity_direction / gn;
}

// The rotation axis as a unit vector; throws if non-finite or zero.
Vec3 validatedUnitAxis(const Vec3& axis) {
  requireFinite(axis, "axis");
  const double an = axis.norm();
  if (an == 0) throw std::invalid_argument("axis must be nonzero");
  return axis / an;
}

// The horizontal (normal to g^) direction closest to world x, or to world y when g^ is (nearly) along x.
Vec3 horizontalAxis(const Vec3& g_hat) {
  Vec3 axis = Vec3::UnitX() - g_hat.dot(Vec3::UnitX()) * g_hat;
  if (axis.norm() < 0.1) axis = Vec3::UnitY() - g_hat.dot(Vec3::UnitY()) * g_hat;
  axis -= g_hat.dot(axis) * g_hat;  // second Gram-Schmidt pass: exact orthogonality to rounding
  return axis.normalized();
}

}  // namespace

HelicalMobility HelicalMobility::fromResistance(double a11, double a22, double b11) {
  requireFinite(a11, "a11");
  requireFinite(a22, "a22");
  requireFinite(b11, "b11");
  if (a11 <= 0 || a22 <= 0) throw std::invalid_argument("a11 and a22 must be > 0");
  HelicalMobility m;  // seed ch.2 sec.4.3, from eq 40 with diagonal A
  m.d11 = 1.0 / a11;
  m.d22 = 1.0 / a22;
  m.e11 = -b11 / a11;
  return m;
}

HelicalVelocitySolution solveHelicalVelocity(const Vec3& velocity, const Vec3& gravity_direction, double weight,
                                             const HelicalMobility& mobility) {
  requireFinite(velocity, "velocity");
  validateMobility(mobility);
  const Vec3 g_hat = validatedGravityUnit(gravity_direction, weight);
  const Vec3 f = weight * g_hat;  // non-fluidic force (sec.3: weight is the only one)

  // Eq 54 with x_p = x~:  v = d11 (f.x~) x~ + d22 (f - (f.x~) x~) + e11 Omega x~.
  // Hence u := v - d22 f = [(d11 - d22)(f.x~) + e11 Omega] x~ is parallel to x~ (docs/physics.md).
  const Vec3 u = velocity - mobility.d22 * f;
  const double u_norm = u.norm();
  const double scale = velocity.norm() + mobility.d22 * weight;
  HelicalVelocitySolution sol;
  if (u_norm <= 64 * std::numeric_limits<double>::epsilon() * scale || u_norm == 0) {
    // v = d22 f: sinking broadside without rotation. Any axis normal to g^ with Omega = 0 solves eq 54.
    sol.axis = horizontalAxis(g_hat);  // g^ = 0 (weightless, no direction given) yields world x
    sol.omega = 0;
    sol.angular_velocity.setZero();
    sol.axis_arbitrary = true;
    return sol;
  }
  const Vec3 u_hat = u / u_norm;
  // With x~ = sigma u^, Omega = sigma (|u| - (d11 - d22)(f.u^)) / e11; pick sigma so that Omega >= 0.
  const double lambda = u_norm - (mobility.d11 - mobility.d22) * f.dot(u_hat);
  const double sigma = lambda >= 0 ? 1.0 : -1.0;
  sol.axis = sigma * u_hat;
  sol.omega = sigma * lambda / mobility.e11;
  sol.angular_velocity = (lambda / mobility.e11) * u_hat;  // = omega * axis, sign-free form
  sol.axis_arbitrary = false;
  return sol;
}

double helicalOmegaForAxis(const Vec3& velocity, const Vec3& axis, const Vec3& gravity_direction, double weight,
                           const HelicalMobility& mobility) {
  requireFinite(velocity, "velocity");
  validateMobility(mobility);
  const Vec3 g_hat = validatedGravityUnit(gravity_direction, weight);
  const Vec3 x = validatedUnitAxis(axis);
  // d/dOmega |v - v54(x, Omega)|^2 = 0  <=>  x.v = d11 (f.x) + e11 Omega   (eq 54 dotted with x).
  return (velocity.dot(x) - mobility.d11 * weight * g_hat.dot(x)) / mobility.e11;
}

Vec3 helicalVelocity(const Vec3& axis, double omega, const Vec3& gravity_direction, double weight,
                     const HelicalMobility& mobility) {
  requireFinite(omega, "omega");
  validateMobility(mobility);
  const Vec3 g_hat = validatedGravityUnit(gravity_direction, weight);
  const Vec3 x = validatedUnitAxis(axis);
  const Vec3 f = weight * g_hat;
  const double fx = f.dot(x);
  // Eq 54.
  return mobility.d11 * fx * x + mobility.d22 * (f - fx * x) + mobility.e11 * omega * x;
}

HelicalVelocitySolution solveHelicalVelocityPrinted(const Vec3& velocity, const Vec3& gravity_direction,
                                                    double weight, const HelicalMobility& mobility) {
  requireFinite(velocity, "velocity");
  validateMobility(mobility);
  const Vec3 g_hat = validatedGravityUnit(gravity_direction, weight);
  const double d11 = mobility.d11, d22 = mobility.d22, e11 = mobility.e11;
  const double f_norm = weight;  // ||f|| = ||m g||
  const double v_norm = velocity.norm();
  const Vec3 v_ver = velocity.dot(g_hat) * g_hat;  // eq 44
  const Vec3 v_hor = velocity - v_ver;              // eq 45
  HelicalVelocitySolution sol;
  if (v_hor.norm() == 0) {
    sol.axis = -g_hat;                               // eq 46
    sol.omega = (v_norm + d11 * f_norm) / e11;       // eq 47 (as printed, with ||v||)
  } else {
    const double alpha = std::atan(v_hor.norm() / v_ver.norm());  // as printed: both norms, atan
    const double psi = std::atan(d22 * f_norm * std::sin(alpha) / (v_norm + d22 * f_norm * std::cos(alpha)));  // eq 58
    const Vec3 v_tilde = v_hor - v_hor.norm() * std::tan(kPi / 2 - alpha + psi) * g_hat;
    sol.axis = v_tilde / v_tilde.norm();                                                      // eq 59
    sol.omega = (v_norm * std::cos(psi) + d11 * f_norm * std::cos(psi - alpha)) / e11;        // eq 60
  }
  sol.angular_velocity = sol.omega * sol.axis;
  sol.axis_arbitrary = false;
  return sol;
}

}  // namespace rotamag
