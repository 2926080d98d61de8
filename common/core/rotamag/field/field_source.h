#pragma once
// Field sources: the field B and its gradient at a point for a source's present state. The plant sums every source
// it simulates (FieldSourceSet); a planner mode inverts the one source it commands (the coils' field-per-ampere
// matrix, or the rotating dipole's ch.4 position/axis solutions). Pure: Eigen only; evaluation does not allocate.
//
// A source object is scratch: it holds its state (currents, magnet pose and spin angle), set by its owner before
// sampling; the const model it wraps (coil geometry, magnet parameters) does not change.
#include <memory>
#include <vector>

#include "rotamag/magnetics/coil_system.h"
#include "rotamag/util/types.h"

namespace rotamag::field {

class FieldSource {
 public:
  virtual ~FieldSource() = default;
  // B [T] and grad(i, j) = dB_i/dx_j [T/m] at the world point p [m], for the present state.
  virtual FieldSample sample(const Vec3& p) const = 0;
  virtual std::unique_ptr<FieldSource> clone() const = 0;
};

// The three Helmholtz pairs (seed ch.2 sec.4.1) driven by channel currents; exact loop field (Biot-Savart).
class CoilFieldSource final : public FieldSource {
 public:
  explicit CoilFieldSource(CoilSystem coils) : coils_(std::move(coils)) {}
  void setCurrents(const Vec3& currents) { currents_ = currents; }
  const Vec3& currents() const { return currents_; }
  const CoilSystem& coils() const { return coils_; }
  FieldSample sample(const Vec3& p) const override { return coils_.field(currents_, p); }
  std::unique_ptr<FieldSource> clone() const override { return std::make_unique<CoilFieldSource>(*this); }

 private:
  CoilSystem coils_;
  Vec3 currents_ = Vec3::Zero();  // [A]
};

// The actuator magnet of seed ch.4 (and ch.5), in its own frame a: a dipole of |m_a| along `moment_direction`,
// spinning about `spin_axis` (ch.4 assumes m_a normal to the spin axis, m_a^T w_a = 0; not required here).
struct DipoleMagnet {
  double moment = 12.6;                   // |m_a| [A m^2] (ch.5: 25.4 mm NdFeB N42 cylinder, 12.6 A m^2)
  Vec3 moment_direction = Vec3::UnitZ();  // at spin angle 0, magnet frame (normalised on construction)
  Vec3 spin_axis = Vec3::UnitX();         // magnet frame (normalised on construction)
};

// Pose and spin of the actuator magnet (what the robot arm and the spin motor set).
struct DipoleState {
  Vec3 position = Vec3::Zero();             // magnet centre, world [m]
  Quat orientation = Quat::Identity();      // world_R_magnet
  double spin_angle = 0.0;                  // about spin_axis [rad]
};

// Point-dipole model of the rotating magnet: ch.4 eq 3 (h = H(p^) m_a / (4 pi |p|^3), B = mu0 h, ch.5 eq 1) and its
// analytic gradient (rotamag/magnet/dipole_field.h; the force on a device, m_d . grad B, is ch.4 eq 21). Singular at
// the magnet centre (non-finite there).
class RotatingDipoleSource final : public FieldSource {
 public:
  // Throws std::invalid_argument for a non-positive moment or a zero direction/axis.
  explicit RotatingDipoleSource(DipoleMagnet magnet, const DipoleState& state = DipoleState());
  void setState(const DipoleState& state);
  const DipoleState& state() const { return state_; }
  const DipoleMagnet& magnet() const { return magnet_; }
  // m_a in the world: |m_a| world_R_magnet Rot(spin_axis, spin_angle) moment_direction [A m^2].
  const Vec3& moment() const { return moment_world_; }
  // Spin axis in the world (the actuator rotation axis w_a of ch.4).
  Vec3 spinAxis() const { return state_.orientation * magnet_.spin_axis; }
  FieldSample sample(const Vec3& p) const override;
  std::unique_ptr<FieldSource> clone() const override { return std::make_unique<RotatingDipoleSource>(*this); }

 private:
  DipoleMagnet magnet_;
  DipoleState state_;
  Vec3 moment_world_ = Vec3::Zero();
};

// Superposition of sources (fields and gradients add). Copying clones the sources.
class FieldSourceSet {
 public:
  FieldSourceSet() = default;
  FieldSourceSet(const FieldSourceSet& other);
  FieldSourceSet& operator=(const FieldSourceSet& other);
  FieldSourceSet(FieldSourceSet&&) = default;
  FieldSourceSet& operator=(FieldSourceSet&&) = default;

  int add(std::unique_ptr<FieldSource> source);  // returns its index
  int size() const { return static_cast<int>(sources_.size()); }
  FieldSource& source(int i) { return *sources_[i]; }
  const FieldSource& source(int i) const { return *sources_[i]; }

  // Sum over the sources (zero for an empty set). No allocation.
  FieldSample sample(const Vec3& p) const;

 private:
  std::vector<std::unique_ptr<FieldSource>> sources_;
};

}  // namespace rotamag::field
