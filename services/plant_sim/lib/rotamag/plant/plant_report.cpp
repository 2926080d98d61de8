#include "rotamag/plant/plant_report.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <limits>

#include "rotamag/device/rolling_cylinder.h"
#include "rotamag/device/rolling_sphere.h"
#include "rotamag/device/threaded_capsule.h"

namespace rotamag::plant {

double referenceFieldMagnitude(const PlantModel& model) {
  const Mat3 per_amp = model.coils().fieldPerAmpMatrix(Vec3::Zero());
  double b = std::numeric_limits<double>::infinity();
  for (int c = 0; c < PlantModel::kChannels; ++c)
    b = std::min(b, per_amp.col(c).norm() * model.amplifier(c).continuous_current);
  return b;
}

void logPlantSummary(const PlantModel& model) {
  const PlantConfig& cfg = model.config();
  spdlog::info("plant: fluid eta = {} Pa s, rho = {} kg/m^3, gravity = [{}, {}, {}] m/s^2", cfg.fluid.viscosity,
               cfg.fluid.density, cfg.gravity.x(), cfg.gravity.y(), cfg.gravity.z());
  spdlog::info("plant: coils from {}", cfg.coils_file.empty() ? std::string("built-in seed Table 1") : cfg.coils_file);
  for (int c = 0; c < PlantModel::kChannels; ++c) {
    const AmplifierChannel& a = model.amplifier(c);
    spdlog::info("plant: channel {}: R = {} Ohm, L = {} mH, Kp = {:.1f} V/A (loop {:.0f} Hz), peak {} A, "
                 "continuous {} A, supply {} V", c, a.resistance, a.inductance * 1e3, a.kp, a.bandwidthHz(),
                 a.peak_current, a.continuous_current, a.supply_voltage);
  }
  const double b_ref = referenceFieldMagnitude(model);
  if (const contact::Container* box = model.container())
    spdlog::info("plant: container [{:.4g}, {:.4g}] x [{:.4g}, {:.4g}] x [{:.4g}, {:.4g}] m (walls for every device)",
                 box->min.x(), box->max.x(), box->min.y(), box->max.y(), box->min.z(), box->max.z());
  if (model.deviceCount() > 1)
    spdlog::info("plant: {} devices; magnetic interaction {}, contact between devices {}", model.deviceCount(),
                 model.config().interaction.magnetic ? "on" : "off", model.config().interaction.contact ? "on" : "off");
  for (int k = 0; k < model.deviceCount(); ++k) {
    if (const auto* s = dynamic_cast<const device::RollingSphereModel*>(&model.device(k))) {
      spdlog::info("plant: device {}: rolling_sphere r = {} m, |m| = {:.4g} A m^2, weight less buoyancy {:.4g} N; "
                   "c_t = {:.4g} N s/m, c_r = {:.4g} N m s, c_roll = c_r + c_t r^2 = {:.4g} N m s; step-out "
                   "m|B|/c_roll = {:.4g} rad/s per mT{}", s->spec.device_id, s->radius, s->dipole.norm(),
                   s->net_weight.norm(), s->c_translation, s->c_rotation, s->c_rolling, s->stepOutRate(1e-3),
                   model.floor().present || model.lumen() ? "" : " (no floor or lumen configured: it sinks)");
      continue;
    }
    if (const auto* c = dynamic_cast<const device::ThreadedCapsuleModel*>(&model.device(k))) {
      spdlog::info("plant: device {}: threaded_capsule R = {} m, pitch {} m, |m| = {:.4g} A m^2, weight {:.4g} N; "
                   "thread A = {:.4g} N s/m, B = {:.4g} N s, C = {:.4g} N m s, c = C - B^2/A = {:.4g} N m s; "
                   "advance {:.4g} mm/rad (no slip {:.4g}); step-out m|B|/c = {:.4g} rad/s per mT{}",
                   c->spec.device_id, c->crest_radius, c->spec.thread_pitch, c->dipole.norm(), c->net_weight.norm(),
                   c->a_axial, c->b_coupling, c->c_spin, c->c_drag, c->advancePerRadian() * 1e3,
                   c->spec.thread_pitch / (2.0 * kPi) * 1e3, c->stepOutRate(1e-3),
                   model.lumen() ? "" : " (no lumen configured)");
      continue;
    }
    if (const auto* r = dynamic_cast<const device::RollingCylinderModel*>(&model.device(k))) {
      spdlog::info("plant: device {}: rolling_cylinder a = {} m, L = {} m, |m| = {:.4g} A m^2, weight less buoyancy "
                   "{:.4g} N; c = {:.4g} N m s, {:.4g} mm per revolution (slip ratio {:.3f}); step-out m|B|/c = "
                   "{:.4g} Hz at 8 mT", r->spec.device_id, r->radius, r->length, r->dipole.norm(), r->net_weight.norm(),
                   r->rolling_drag, r->spec.distance_per_revolution * 1e3, r->slip_ratio,
                   r->stepOutRate(8e-3) / (2.0 * kPi));
      continue;
    }
    if (model.device(k).type() != DeviceType::kHelicalSwimmer) {
      spdlog::info("plant: device {}: type {}", model.device(k).deviceId(), deviceTypeName(model.device(k).type()));
      continue;
    }
    const device::HelicalSwimmerModel& d = model.swimmer(k);
    const HelicalMobility hm = d.helicalMobility();
    const HelicalMobility hd = d.helicalMobilityDiagonal();
    spdlog::info("plant: device {}: resistance model {}", d.device_id,
                 d.model == ResistanceModel::kRft ? "rft" : "measured");
    spdlog::info("plant: device {}: RFT a11 = {:.4g} N s/m, a22 = {:.4g} N s/m, b11 = {:.4g} N s, c11 = {:.4g} N m s"
                 " (seed sec.4.3 measured 0.42, 4.4, -3.9e-05)", d.device_id, d.rft.A(0, 0), d.rft.A(1, 1),
                 d.rft.B(0, 0), d.rft.C(0, 0));
    spdlog::info("plant: device {}: d11 = {:.4g} m/(N s), d22 = {:.4g} m/(N s), e11 = {:.4g} m from D = A^-1, "
                 "E = -A^-1 B (eq 40); 1/a11 = {:.4g}, 1/a22 = {:.4g}, -b11/a11 = {:.4g} (sec.4.3; seed measured "
                 "2.4, 0.23, 9.3e-05)", d.device_id, hm.d11, hm.d22, hm.e11, hd.d11, hd.d22, hd.e11);
    spdlog::info("plant: device {}: weight less buoyancy {:.4g} N ({} kg, {} m^3), |m| = {:.4g} A m^2",
                 d.device_id, d.net_weight.norm(), d.mass, d.volume, d.dipole.norm());
    const double per_mt = d.stepOutRate(1e-3);
    spdlog::info("plant: device {}: step-out estimate m|B|/c_eff (c_eff = {:.4g} N m s): {:.4g} rad/s per mT; "
                 "{:.4g} rad/s ({:.3g} Hz) at {:.3g} mT", d.device_id, d.effectiveAxialDrag(), per_mt,
                 d.stepOutRate(b_ref), d.stepOutRate(b_ref) / (2.0 * kPi), b_ref * 1e3);
  }
}

}  // namespace rotamag::plant
