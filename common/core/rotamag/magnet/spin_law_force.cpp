#include "rotamag/magnet/spin_law_force.h"

#include <cmath>

#include "rotamag/magnet/dipole_field.h"
#include "rotamag/magnet/spin_law.h"

namespace rotamag::magnet {

// ch.5 eq 4.
double spinLawLateralForce(double m_d_norm, double m_a_norm, double distance, double theta) {
  const double c2 = std::cos(theta) * std::cos(theta);
  const double d4 = distance * distance * distance * distance;
  return 3.0 * kMu0 * m_d_norm * m_a_norm / (4.0 * kPi * d4) * (1.0 + c2) / std::sqrt(1.0 + 3.0 * c2);
}

// ch.5 text after eq 4 (averages), with ch.4 eq 21 for the force and ch.5 eq 3 for the time weight.
SpinLawMeanForce spinLawCycleAveragedForce(double m_d_norm, double m_a_norm, double distance, double k_ratio,
                                           int n) {
  const double alpha = std::asin(k_ratio);
  const Vec3 p = distance * Vec3::UnitZ();
  double wsum = 0.0;
  Vec3 fsum = Vec3::Zero();
  for (int i = 0; i < n; ++i) {
    const double theta = 2.0 * kPi * i / n;
    const Vec3 m_a = m_a_norm * Vec3(0.0, -std::sin(theta), std::cos(theta));
    const double phi = spinLawFieldAngle(theta) - alpha;
    const Vec3 m_d = m_d_norm * Vec3(0.0, std::sin(phi), std::cos(phi));
    const double w = 1.0 / spinLawRate(1.0, theta);  // dt ∝ dtheta / theta_dot
    fsum += w * dipoleForce(m_a, m_d, p);
    wsum += w;
  }
  const Vec3 f = fsum / wsum;
  return {-f.y(), -f.z()};
}

}  // namespace rotamag::magnet
