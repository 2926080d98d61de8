#pragma once
// type: helical_swimmer. Const model of one magnetic helical swimmer in a fluid: the 6x6 resistance of seed ch.2
// eq 35 about O_h in the helix frame (RFT, eqs 2-38, or the seed's measured entries, sec.4.3), its precomputed
// inverse (the mobility), the magnet and the weight less buoyancy. Body frame = helix frame.
#include <string>

#include "rotamag/control/velocity_control.h"
#include "rotamag/device/device_model.h"
#include "rotamag/swimmer/resistance.h"

namespace rotamag::device {

// The BodyDynamics entries (mobility6, magnet_offset = k, dipole, net_weight, ...) are public members, in the helix
// frame.
class HelicalSwimmerModel final : public DeviceModel, public BodyDynamics {
 public:
  // Throws ConfigError if the description is invalid or the resistance matrix is not symmetric positive definite.
  static HelicalSwimmerModel make(const DeviceDescription& spec, const FluidConfig& fluid, const Vec3& gravity);

  DeviceType type() const override { return DeviceType::kHelicalSwimmer; }
  const DeviceDescription& description() const override { return spec; }
  const BodyDynamics& dynamics() const override { return *this; }
  // Estimate m |B| / c_eff [rad/s] (seed ch.3 eq 3: the largest synchronous rotation rate).
  double stepOutRate(double field_magnitude) const override;
  // Seed ch.2 eq 54 solved by solveHelicalVelocity (control/velocity_control.h) with helicalMobility().
  FieldRotation fieldRotationFor(const Vec3& velocity) const override;
  CameraAppearance appearance() const override;

  // Seed eqs 40-41: d11 = D_11, d22 = D_22, e11 = E_11 with D = A^-1, E = -A^-1 B (full matrices).
  HelicalMobility helicalMobility() const;
  // Seed sec.4.3's shortcut d11 = 1/a11, d22 = 1/a22, e11 = -b11/a11, exact when A is diagonal. The RFT A has a
  // small a13 (the helix ends at half a turn), which moves e11 by ~0.6 % (docs/plant.md).
  HelicalMobility helicalMobilityDiagonal() const;
  // Rotational drag about x_h when force and the other torques are zero: 1 / (mobility6)_{44}.
  // Without the off-axis RFT couplings this is c11 - b11^2/a11 (eliminating v from eq 1).
  double effectiveAxialDrag() const;

  DeviceDescription spec;
  std::string device_id;
  ResistanceModel model = ResistanceModel::kRft;
  ResistanceMatrices rft;         // resistive-force theory at the fluid viscosity (always kept, for reporting)
  ResistanceMatrices resistance;  // what the dynamics use (rft, or rft with the measured a11, a22, b11)
  double mass = 0.0;              // [kg]
  double volume = 0.0;            // [m^3]
};

}  // namespace rotamag::device
