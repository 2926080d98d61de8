#include "calibrate_swimmer.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace rotamag {

std::vector<AxisSample> SwimmerExperiment::recordAxis(const Vec3&, double, double) {
  throw std::runtime_error("this experiment cannot measure the device's axis");
}

SwimmerCalibrationResult calibrateHelicalSwimmer(SwimmerExperiment& experiment,
                                                 const SwimmerCalibrationSettings& s) {
  if (!(s.weight > 0) || !std::isfinite(s.weight))
    throw std::invalid_argument("calibration needs the swimmer's net weight > 0 [N]");
  if (!s.gravity_direction.allFinite() || s.gravity_direction.norm() < 1e-12)
    throw std::invalid_argument("gravity direction must be a non-zero vector");
  if (!(s.probe_omega > 0)) throw std::invalid_argument("probe_omega must be > 0");
  const Vec3 g = s.gravity_direction.normalized();
  const Vec3 up = -g;
  // A horizontal axis: the world axis least aligned with g, made orthogonal to it.
  Vec3 seed_dir = std::abs(g.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 horizontal = (seed_dir - seed_dir.dot(g) * g).normalized();

  SwimmerCalibrationResult r;
  std::ostringstream log;
  log.precision(6);

  // 1. Axis vertical, omega = 0: (eq 35) f = a11 v along x_h.
  const double v_vertical = experiment.measureVelocity(up, 0.0).dot(g);
  if (!(v_vertical > 0)) throw std::runtime_error("vertical sinking speed not positive: is the device heavier than the fluid?");
  r.a11 = s.weight / v_vertical;
  log << "sinking, axis vertical:   " << v_vertical * 1e3 << " mm/s -> a11 = " << r.a11 << " N s/m\n";

  // 2. Axis horizontal, omega = 0: f = a22 v normal to x_h.
  const double v_horizontal = experiment.measureVelocity(horizontal, 0.0).dot(g);
  if (!(v_horizontal > 0)) throw std::runtime_error("horizontal sinking speed not positive");
  r.a22 = s.weight / v_horizontal;
  log << "sinking, axis horizontal: " << v_horizontal * 1e3 << " mm/s -> a22 = " << r.a22 << " N s/m\n";

  // 3. Axis vertical, rotating: upward speed is affine in Omega (eq 54, vertical case:
  //    v_up = e11 Omega - d11 W). Secant search for v_up = 0; at hover f = b11 omega (eq 35, v = 0).
  double w0 = s.probe_omega, w1 = 2.0 * s.probe_omega;
  double u0 = experiment.measureVelocity(up, w0).dot(up);
  double u1 = experiment.measureVelocity(up, w1).dot(up);
  log << "rotating about vertical:  " << w0 << " rad/s -> " << u0 * 1e3 << " mm/s up; " << w1 << " rad/s -> "
      << u1 * 1e3 << " mm/s up\n";
  for (int i = 0; i <= s.hover_refinements; ++i) {
    if (!(u1 != u0)) throw std::runtime_error("hover search: upward speed does not change with rotation speed");
    const double w2 = w1 - u1 * (w1 - w0) / (u1 - u0);
    if (!(w2 > 0) || !std::isfinite(w2)) throw std::runtime_error("hover search diverged (no propulsion?)");
    w0 = w1;
    u0 = u1;
    w1 = w2;
    u1 = experiment.measureVelocity(up, w1).dot(up);
    log << "hover search:             " << w1 << " rad/s -> " << u1 * 1e3 << " mm/s up\n";
  }
  r.hover_omega = w1;
  r.residual_hover_speed = u1;
  r.b11 = -s.weight / r.hover_omega;

  DeviceCalibration& c = r.calibration;
  c.device_id = s.device_id;
  c.mobility = HelicalMobility::fromResistance(r.a11, r.a22, r.b11);  // sec.4.3
  c.weight = s.weight;
  c.gravity_direction = g;
  c.step_out_frequency = s.step_out_frequency;
  c.field_magnitude = s.field_magnitude;
  c.source = "measured (seed ch.2 sec.4.3 routine)";
  log << "b11 = " << r.b11 << " N s; d11 = " << c.mobility.d11 << ", d22 = " << c.mobility.d22
      << " m/(N s), e11 = " << c.mobility.e11 << " m\n";
  r.report = log.str();
  return r;
}

}  // namespace rotamag
