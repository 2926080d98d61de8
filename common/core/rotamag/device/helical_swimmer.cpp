// type: helical_swimmer (seed ch.2): RFT or measured resistance, mobility, step-out, the eq 54 inverse.
#include "rotamag/device/helical_swimmer.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <sstream>
#include <stdexcept>

#include "rotamag/util/config_error.h"

namespace rotamag::device {

HelicalSwimmerModel HelicalSwimmerModel::make(const DeviceDescription& spec, const FluidConfig& fluid,
                                              const Vec3& gravity) {
  validate(spec);
  HelicalSwimmerModel d;
  d.spec = spec;
  d.device_id = spec.device_id;
  d.model = spec.resistance_model;

  HelixGeometry helix;
  helix.turns = spec.turns;
  helix.helix_radius = spec.helix_radius;
  HeadGeometry head;
  head.radius = spec.head_radius;
  head.offset = spec.head_offset;
  head.viscosity = fluid.viscosity;
  try {
    helix.pitch_angle = pitchAngleFromPitch(spec.helix_radius, spec.pitch);
    // Slender-body drag per unit length (seed eqs 2-3 with ref [15]); linear in eta.
    const DragCoefficients xi = lighthillDrag(fluid.viscosity, spec.filament_radius, spec.pitch, helix.pitch_angle);
    d.rft = swimmerResistance(helix, xi, head);  // eqs 35-38 about O_h
  } catch (const std::invalid_argument& e) {
    throw ConfigError(spec.source_file + ": helix: " + e.what());
  }

  d.resistance = d.rft;
  if (spec.resistance_model == ResistanceModel::kMeasured) {
    // Seed sec.4.3 measured a11, a22 (sinking with omega = 0) and b11 (hover at 2.23 Hz) in corn syrup;
    // every entry of eq 35 is linear in eta (sec.4.4), so they are scaled to the plant viscosity.
    const double s = fluid.viscosity / spec.measured.viscosity;
    d.resistance.A(0, 0) = spec.measured.a11 * s;
    d.resistance.A(1, 1) = spec.measured.a22 * s;
    d.resistance.A(2, 2) = spec.measured.a22 * s;
    d.resistance.B(0, 0) = spec.measured.b11 * s;
  }
  d.resistance6 = d.resistance.full();
  const Mat6 sym = 0.5 * (d.resistance6 + d.resistance6.transpose());
  Eigen::LLT<Mat6> llt(sym);
  if (llt.info() != Eigen::Success || (sym - d.resistance6).norm() > 1e-9 * d.resistance6.norm()) {
    std::ostringstream os;
    os << spec.source_file << ": resistance_model "
       << (spec.resistance_model == ResistanceModel::kMeasured ? "measured" : "rft")
       << ": the 6x6 resistance matrix [A B; B^T C] (seed ch.2 eq 35) is not symmetric positive definite"
       << " (a11 = " << d.resistance.A(0, 0) << ", a22 = " << d.resistance.A(1, 1) << ", b11 = " << d.resistance.B(0, 0)
       << ", c11 = " << d.resistance.C(0, 0) << "): this swimmer would gain energy from the fluid";
    throw ConfigError(os.str());
  }
  d.mobility6 = llt.solve(Mat6::Identity());

  d.magnet_offset = Vec3(spec.head_offset, 0.0, 0.0);
  d.dipole = spec.moment * spec.dipole_direction.normalized();
  d.com_offset = Vec3(spec.com_offset, 0.0, 0.0);
  d.mass = spec.mass;
  d.volume = spec.volume;
  // Weight less buoyancy (the only non-magnetic non-fluidic force, seed ch.2 sec.3: f = m g).
  d.net_weight = (spec.mass - fluid.density * spec.volume) * gravity;
  return d;
}

HelicalMobility HelicalSwimmerModel::helicalMobility() const {
  const Mat3 D = resistance.D();
  const Mat3 E = resistance.E();
  HelicalMobility m;
  m.d11 = D(0, 0);
  m.d22 = D(1, 1);
  m.e11 = E(0, 0);
  return m;
}

HelicalMobility HelicalSwimmerModel::helicalMobilityDiagonal() const {
  HelicalMobility m;
  m.d11 = 1.0 / resistance.A(0, 0);
  m.d22 = 1.0 / resistance.A(1, 1);
  m.e11 = -resistance.B(0, 0) / resistance.A(0, 0);
  return m;
}

double HelicalSwimmerModel::effectiveAxialDrag() const { return 1.0 / mobility6(3, 3); }

double HelicalSwimmerModel::stepOutRate(double field_magnitude) const {
  return dipole.norm() * field_magnitude / effectiveAxialDrag();
}

FieldRotation HelicalSwimmerModel::fieldRotationFor(const Vec3& velocity) const {
  // f = W g^ with W >= 0: the direction of the net weight (up for a buoyant swimmer); any direction when W = 0.
  const double w = net_weight.norm();
  const Vec3 g_dir = w > 0.0 ? Vec3(net_weight / w) : Vec3(-Vec3::UnitZ());
  const HelicalVelocitySolution s = solveHelicalVelocity(velocity, g_dir, w, helicalMobility());
  FieldRotation r;
  r.axis = s.axis;
  r.omega = s.omega;
  r.axis_arbitrary = s.axis_arbitrary;
  return r;
}

CameraAppearance HelicalSwimmerModel::appearance() const {
  CameraAppearance a;
  a.turns = spec.turns;
  a.helix_radius = spec.helix_radius;
  a.pitch = spec.pitch;
  a.filament_radius = spec.filament_radius;
  a.head_radius = spec.head_radius;
  a.head_offset = spec.head_offset;
  return a;
}

}  // namespace rotamag::device
