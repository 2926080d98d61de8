// JSON calculators of the permanent-magnet rig (seed ch.4 eqs 3, 5-21; ch.5 eqs 1-3). See magnet_solve.h.
#include "magnet_solve.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "json_fields.h"
#include "rotamag/magnet/axis_map.h"
#include "rotamag/magnet/dipole_field.h"
#include "rotamag/magnet/field_rotation.h"
#include "rotamag/magnet/position_solutions.h"
#include "rotamag/magnet/spin_law.h"

namespace rotamag {

using nlohmann::json;
using namespace json_fields;

// ch.4 eq 3; ch.5 eq 1 for B = mu0 H.
json solveDipoleFieldJson(const json& in) {
  requireObject(in, {"moment", "position"});
  const Vec3 m = vector3(in, "moment");
  const Vec3 p = nonZeroVector3(in, "position");
  const Vec3 h = magnet::dipoleFieldH(m, p);
  requireFiniteResult(h.allFinite(), "field 'position'", "too close to the magnet centre");
  return {{"field", toJson(h)}, {"flux_density", toJson(kMu0 * h)}};
}

// ch.4 eqs 2, 21: f = mu0 (m_d · ∇) h.
json solveDipoleForceJson(const json& in) {
  requireObject(in, {"moment", "device_moment", "position"});
  const Vec3 m_a = vector3(in, "moment");
  const Vec3 m_d = vector3(in, "device_moment");
  const Vec3 p = nonZeroVector3(in, "position");
  const Vec3 f = magnet::dipoleForce(m_a, m_d, p);
  requireFiniteResult(f.allFinite(), "field 'position'", "too close to the magnet centre");
  return {{"force", toJson(f)}};
}

// ch.4 eq 5 (inverse) and eq 6 (forward).
json solveMagnetAxisJson(const json& in) {
  requireObject(in, {"position", "field_axis", "actuator_axis"});
  const bool has_h = in.contains("field_axis"), has_a = in.contains("actuator_axis");
  if (has_h == has_a)
    throw std::invalid_argument(std::string("fields 'field_axis', 'actuator_axis': give exactly one (") +
                                (has_h ? "both" : "neither") + " given)");
  const Vec3 p = nonZeroVector3(in, "position");
  if (has_h) return {{"actuator_axis", toJson(magnet::actuatorAxisFromFieldAxis(unitVector3(in, "field_axis"), p))}};
  return {{"field_axis", toJson(magnet::fieldAxisFromActuatorAxis(unitVector3(in, "actuator_axis"), p))}};
}

// ch.4 eqs 7-13.
json solveMagnetPositionsJson(const json& in) {
  requireObject(in, {"field_axis", "actuator_axis", "distance"});
  const Vec3 w_h = unitVector3(in, "field_axis");
  const Vec3 w_a = unitVector3(in, "actuator_axis");
  const double d = in.contains("distance") ? positive(in, "distance") : 1.0;
  const magnet::PositionSolution s = magnet::solvePositions(w_h, w_a, d);
  json out;
  json positions = json::array();
  for (int k = 0; k < s.count; ++k) positions.push_back(toJson(s.positions[static_cast<std::size_t>(k)]));
  switch (s.kind) {
    case magnet::PositionKind::kGeneral: out["kind"] = "general"; break;
    case magnet::PositionKind::kAxial: out["kind"] = "axial"; break;
    case magnet::PositionKind::kRadial:
      out["kind"] = "radial";
      out["plane_normal"] = toJson(s.plane_normal);
      break;
  }
  out["positions"] = positions;
  return out;
}

// ch.4 eqs 15, 16 (with p̃; the printed eq 16 has p̂, see docs/physics.md).
json solveMagnetFieldRangeJson(const json& in) {
  requireObject(in, {"position", "actuator_axis", "moment_magnitude"});
  const Vec3 p = nonZeroVector3(in, "position");
  const Vec3 w_a = unitVector3(in, "actuator_axis");
  const double m = positive(in, "moment_magnitude");
  const magnet::FieldRange r = magnet::fieldRange(m, w_a, p);
  requireFiniteResult(std::isfinite(r.h_max) && std::isfinite(r.h_min), "fields 'position', 'moment_magnitude'",
                      "field out of range");
  return {{"field_min", r.h_min}, {"field_max", r.h_max}, {"flux_density_min", kMu0 * r.h_min},
          {"flux_density_max", kMu0 * r.h_max}};
}

// The field direction's angular velocity: with h = H m / (4 pi |p|^3) and dm/dt = w_a x m (rigid magnet),
// w_h = h x dh/dt / |h|^2 = (H m) x (H (w_a x m)) / |H m|^2, i.e. 2 H^-1 (|m|^2 w_a - (m·w_a) m) / |H m|^2 by
// (Ha) x (Hb) = det(H) H^-T (a x b). For m ⟂ w_a this is the eq 6 axis times eq 17's speed.
json solveMagnetFieldRotationJson(const json& in) {
  requireObject(in, {"position", "moment", "actuator_angular_velocity"});
  const Vec3 p = nonZeroVector3(in, "position");
  const Vec3 m = nonZeroVector3(in, "moment");  // a zero moment has no field direction
  const Vec3 w_a = vector3(in, "actuator_angular_velocity");
  const Mat3 h = magnet::dipoleMatrix(p);  // the 1/(4 pi |p|^3) scale cancels
  const Vec3 hm = h * m;
  const Vec3 w_h = hm.cross(h * w_a.cross(m)) / hm.squaredNorm();
  requireFiniteResult(w_h.allFinite(), "fields 'moment', 'actuator_angular_velocity'", "out of range");
  return {{"field_angular_velocity", toJson(w_h)}};
}

// ch.4 eq 20.
json solveSyncSpeedJson(const json& in) {
  requireObject(in, {"position", "actuator_axis", "moment_magnitude", "device_moment_magnitude", "rotational_drag"});
  const Vec3 p = nonZeroVector3(in, "position");
  const Vec3 w_a = unitVector3(in, "actuator_axis");
  const double m_a = positive(in, "moment_magnitude");
  const double m_d = positive(in, "device_moment_magnitude");
  const double c = positive(in, "rotational_drag");
  const double w = magnet::maxSyncActuatorSpeed(m_d, c, m_a, w_a, p);
  requireFiniteResult(std::isfinite(w), "fields 'position', 'rotational_drag'", "rate out of range");
  return {{"max_actuator_rate", w}};
}

// ch.5 eq 3 and its period (closed form 2 E(3/4) / K).
json solveLateralLawJson(const json& in) {
  requireObject(in, {"K", "theta"});
  const double k = positive(in, "K");
  const std::vector<double> theta = numbers(in, "theta", 1000000);
  json rates = json::array();
  for (double t : theta) rates.push_back(magnet::spinLawRate(k, t));
  const double period = magnet::spinLawPeriod(k);
  requireFiniteResult(std::isfinite(period) && std::isfinite(magnet::spinLawRate(k, 0.0)), "field 'K'", "out of range");
  return {{"theta_dot", rates}, {"period", period}, {"mean_frequency", magnet::spinLawMeanFrequency(k)}};
}

// ch.5 eq 3: K = mu0 |m| |M| / (8 pi d^3 c).
json solveLateralCoefficientJson(const json& in) {
  requireObject(in, {"device_moment_magnitude", "actuator_moment_magnitude", "distance", "rotational_drag"});
  const double m = positive(in, "device_moment_magnitude");
  const double mm = positive(in, "actuator_moment_magnitude");
  const double d = positive(in, "distance");
  const double c = positive(in, "rotational_drag");
  const double k = magnet::speedCoefficient(m, mm, d, c);
  requireFiniteResult(std::isfinite(k) && k > 0.0, "fields 'distance', 'rotational_drag'", "K out of range");
  return {{"K", k}};
}

namespace {

constexpr long kMaxLateralCycles = 10000;
constexpr double kMaxLateralSteps = 2e7;  // RK4 steps: a few seconds of CPU

}  // namespace

// ch.5 eqs 1-3 integrated by rotamag::magnet::simulateSpinLawLag. Step dt0 = 0.005 / max(K, K_hat): the
// actuator turns at most 8 K_hat dt0 = 0.04 rad a step and the device's relaxation rate (<= 4 K) is resolved.
json solveLateralPhaseJson(const json& in) {
  requireObject(in, {"K_hat", "K", "initial_lag", "cycles"});
  const double k_hat = positive(in, "K_hat");
  const double k = positive(in, "K");
  const double lag0 = number(in, "initial_lag");
  const long cycles = positiveInteger(in, "cycles", kMaxLateralCycles);
  const double duration = static_cast<double>(cycles) * magnet::spinLawPeriod(k_hat);
  const double steps = std::ceil(duration * std::max(k, k_hat) / 0.005);
  if (!(steps <= kMaxLateralSteps))
    throw std::invalid_argument("fields 'cycles', 'K_hat', 'K': needs " + std::to_string(steps) +
                                " integration steps (limit " + std::to_string(static_cast<long>(kMaxLateralSteps)) +
                                "): ask for fewer cycles or a K_hat / K closer to 1");
  const long n = static_cast<long>(steps);
  const double dt = duration / static_cast<double>(n);
  // (n - 0.5) dt: simulateSpinLawLag takes ceil(duration / dt) steps, exactly n here, ending at theta = 2 pi cycles.
  const magnet::SpinLawLagResult r = magnet::simulateSpinLawLag(k_hat, k, lag0, (static_cast<double>(n) - 0.5) * dt, dt);
  double final_lag = r.final_lag - 2.0 * kPi * std::floor(r.final_lag / (2.0 * kPi));
  if (final_lag >= 2.0 * kPi) final_lag = 0.0;  // floor rounding at an exact multiple
  const double steady = magnet::spinLawSteadyLag(k_hat, k);
  json out;
  out["steady_lag"] = std::isnan(steady) ? json(nullptr) : json(steady);
  out["stepped_out"] = r.stepped_out;
  out["final_lag"] = final_lag;
  return out;
}

const std::vector<MagnetCalculator>& magnetCalculators() {
  static const std::vector<MagnetCalculator> kCalculators = {
      {"dipole-field", "seed ch.4 eq 3: point-dipole field H and B at a device position", solveDipoleFieldJson},
      {"dipole-force", "seed ch.4 eq 21: force on the device's dipole", solveDipoleForceJson},
      {"magnet-axis", "seed ch.4 eqs 5, 6: actuator spin axis <-> field rotation axis at a position",
       solveMagnetAxisJson},
      {"magnet-positions", "seed ch.4 eqs 7-13: positions giving a field axis for a fixed actuator axis",
       solveMagnetPositionsJson},
      {"magnet-field-range", "seed ch.4 eqs 15, 16: min/max field over one revolution", solveMagnetFieldRangeJson},
      {"magnet-field-rotation", "seed ch.4 eqs 6, 17: the field's instantaneous angular velocity",
       solveMagnetFieldRotationJson},
      {"sync-speed", "seed ch.4 eq 20: fastest constant spin that keeps the device synchronous", solveSyncSpeedJson},
      {"lateral-law", "seed ch.5 eq 3: spin law rate, period and mean frequency", solveLateralLawJson},
      {"lateral-coefficient", "seed ch.5 eq 3: speed coefficient K from moments, distance and drag",
       solveLateralCoefficientJson},
      {"lateral-phase", "seed ch.5 eqs 1-3: device lag under the spin law with K_hat vs its true K",
       solveLateralPhaseJson},
  };
  return kCalculators;
}

}  // namespace rotamag
