#include "axis_response.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace rotamag {
namespace {

// Angle between two lines (a swimmer's axis has a head, but the step response is about the line).
double lineAngle(const Vec3& a, const Vec3& b) {
  return std::acos(std::clamp(std::abs(a.normalized().dot(b.normalized())), 0.0, 1.0));
}

// Mean of e over [t_i, t_i + window]: a crossing counts only once the following turn stays below on average.
double forwardMean(const std::vector<AxisSample>& s, const std::vector<double>& e, size_t i, double window) {
  double sum = 0;
  size_t n = 0;
  for (size_t j = i; j < e.size() && s[j].t <= s[i].t + window; ++j, ++n) sum += e[j];
  return sum / static_cast<double>(n);
}

// The axis averaged over [t_from, t_to] (as a line: samples are flipped onto the first one's side). A helix's
// axis cones once per rotation around its mean, so the step response is read off the mean over a turn.
Vec3 meanAxis(const std::vector<AxisSample>& s, double t_from, double t_to) {
  Vec3 sum = Vec3::Zero();
  Vec3 ref = Vec3::Zero();
  for (const AxisSample& a : s) {
    if (a.t < t_from || a.t > t_to) continue;
    if (ref.isZero()) ref = a.axis;
    sum += a.axis.dot(ref) >= 0 ? a.axis : Vec3(-a.axis);
  }
  return sum.norm() > 0 ? Vec3(sum.normalized()) : Vec3::Zero();
}

}  // namespace

AxisStepAnalysis analyseAxisStep(const std::vector<AxisSample>& before, const std::vector<AxisSample>& after,
                                 const Vec3& hover_axis, const Vec3& stepped_axis, double period) {
  if (before.size() < 4 || after.size() < 12) throw std::runtime_error("axis response: too few axis samples");
  // Means over whole turns (a part turn biases a mean towards where the cone was), at most the given span.
  auto wholeTurns = [&](double span) { return period > 0 && span > period ? std::floor(span / period) * period : span; };
  auto meanAngle = [](const std::vector<AxisSample>& s, double t_from, const Vec3& to) {
    double sum = 0;
    size_t n = 0;
    for (const AxisSample& a : s)
      if (a.t >= t_from) sum += lineAngle(a.axis, to), ++n;
    return sum / static_cast<double>(std::max<size_t>(n, 1));
  };
  AxisStepAnalysis a;
  a.hover_offset = meanAngle(before, before.back().t - wholeTurns((before.back().t - before.front().t) / 2), hover_axis);
  a.mean_axis_offset = lineAngle(
      meanAxis(before, before.back().t - wholeTurns((before.back().t - before.front().t) / 2), before.back().t),
      hover_axis);
  // The instantaneous angle, not the turn-averaged axis: a step of x~ excites a nutation of x_h about its mean
  // that can outlast the mean's own turn by far (the measured swimmer: ~0.4 s vs ~4.5 s at 1.8 rad/s), and it is
  // the nutation that a position loop turning x~ faster than that keeps excited (docs/physics.md).
  std::vector<double> e(after.size());
  for (size_t i = 0; i < after.size(); ++i) e[i] = lineAngle(after[i].axis, stepped_axis);
  a.initial_error = e.front();
  const double t0 = after.front().t, t_end = after.back().t;
  a.steady_error = meanAngle(after, t_end - wholeTurns((t_end - t0) / 3), stepped_axis);
  a.time_constant = std::numeric_limits<double>::infinity();
  const double drop = a.initial_error - a.steady_error;
  const double threshold = a.steady_error + drop / std::exp(1.0);
  if (drop > 0)
    for (size_t i = 0; i < after.size(); ++i)
      if (e[i] <= threshold && forwardMean(after, e, i, std::max(period, 0.0)) <= threshold) {
        a.time_constant = after[i].t - t0;
        break;
      }
  return a;
}

AxisResponseResult measureAxisResponse(SwimmerExperiment& experiment, const DeviceCalibration& c,
                                       const AxisResponseSettings& s) {
  c.validate("axis response: calibration");
  if (!(s.step_angle > 0) || !(s.step_angle < kPi / 2)) throw std::invalid_argument("step angle must be in (0, pi/2)");
  if (!(s.settle_time > 0) || !(s.record_time > 0)) throw std::invalid_argument("settle and record times must be > 0");
  if (!(c.weight > 0)) throw std::invalid_argument("axis response needs a calibration with weight > 0 (a hover)");
  const Vec3 g = c.gravity_direction.normalized();
  const Vec3 up = -g;
  const Vec3 seed_dir = std::abs(g.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 horizontal = (seed_dir - seed_dir.dot(g) * g).normalized();
  // Hover about the vertical: eq 54 along x~ = up, v_up = e11 Omega - d11 W = 0.
  const double omega = c.mobility.d11 * c.weight / c.mobility.e11;
  if (!(omega > 0) || omega > c.step_out_frequency)
    throw std::runtime_error("hover Omega " + std::to_string(omega) + " rad/s is above the step-out frequency");
  const Vec3 stepped = std::cos(s.step_angle) * up + std::sin(s.step_angle) * horizontal;

  if (s.align_omega > 0) experiment.recordAxis(up, s.align_omega, s.align_time);
  const std::vector<AxisSample> before = experiment.recordAxis(up, omega, s.settle_time);
  const std::vector<AxisSample> after = experiment.recordAxis(stepped, omega, s.record_time);

  AxisResponseResult r;
  r.analysis = analyseAxisStep(before, after, up, stepped, 2 * kPi / omega);
  const AxisStepAnalysis& a = r.analysis;
  std::ostringstream log;
  log.precision(4);
  log << "hover Omega " << omega << " rad/s (d11 W / e11); x_h " << a.hover_offset * 180 / kPi
      << " deg from the vertical in hover (its mean over a turn " << a.mean_axis_offset * 180 / kPi << " deg)\n";
  log << "step of x~ " << s.step_angle * 180 / kPi << " deg: angle(x_h, x~) " << a.initial_error * 180 / kPi
      << " -> " << a.steady_error * 180 / kPi << " deg, 63 % in " << a.time_constant << " s\n";
  if (!std::isfinite(a.time_constant) || a.initial_error - a.steady_error < 0.3 * s.step_angle)
    throw std::runtime_error("the device's axis did not follow the step of x~ (" + log.str() +
                             "): is it magnetised, in the field, and in view?");
  r.response.omega = omega;
  r.response.step = s.step_angle;
  r.response.time_constant = a.time_constant;
  r.response.steady_offset = std::max(0.0, a.steady_error);
  r.response.hover_offset = a.hover_offset;
  r.report = log.str();
  return r;
}

}  // namespace rotamag
