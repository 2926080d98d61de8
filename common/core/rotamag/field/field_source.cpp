// Field sources: coil system, rotating point dipole (seed ch.4 eq 3), and their sum.
#include "rotamag/field/field_source.h"

#include <cmath>
#include <stdexcept>

#include "rotamag/magnet/dipole_field.h"

namespace rotamag::field {

RotatingDipoleSource::RotatingDipoleSource(DipoleMagnet magnet, const DipoleState& state) : magnet_(magnet) {
  if (!(magnet_.moment > 0.0) || !std::isfinite(magnet_.moment))
    throw std::invalid_argument("RotatingDipoleSource: moment must be finite and > 0");
  const double nd = magnet_.moment_direction.norm(), na = magnet_.spin_axis.norm();
  if (!(nd > 1e-12) || !(na > 1e-12) || !std::isfinite(nd) || !std::isfinite(na))
    throw std::invalid_argument("RotatingDipoleSource: moment_direction and spin_axis must be finite, non-zero");
  magnet_.moment_direction /= nd;
  magnet_.spin_axis /= na;
  setState(state);
}

void RotatingDipoleSource::setState(const DipoleState& state) {
  state_ = state;
  state_.orientation.normalize();
  const Eigen::AngleAxisd spin(state_.spin_angle, magnet_.spin_axis);
  moment_world_ = magnet_.moment * (state_.orientation * (spin * magnet_.moment_direction));
}

FieldSample RotatingDipoleSource::sample(const Vec3& p) const {
  // p relative to the magnet centre (the p of ch.4 fig.1).
  const Vec3 r = p - state_.position;
  FieldSample s;
  s.b = magnet::dipoleFieldB(moment_world_, r);             // ch.4 eq 3, B = mu0 h
  s.grad = magnet::dipoleFieldGradientB(moment_world_, r);  // d/dp of eq 3 (symmetric, traceless)
  return s;
}

FieldSourceSet::FieldSourceSet(const FieldSourceSet& other) {
  sources_.reserve(other.sources_.size());
  for (const auto& s : other.sources_) sources_.push_back(s->clone());
}

FieldSourceSet& FieldSourceSet::operator=(const FieldSourceSet& other) {
  if (this != &other) {
    FieldSourceSet copy(other);
    sources_ = std::move(copy.sources_);
  }
  return *this;
}

int FieldSourceSet::add(std::unique_ptr<FieldSource> source) {
  if (!source) throw std::invalid_argument("FieldSourceSet::add: null source");
  sources_.push_back(std::move(source));
  return size() - 1;
}

FieldSample FieldSourceSet::sample(const Vec3& p) const {
  FieldSample total;
  for (const auto& s : sources_) {
    const FieldSample f = s->sample(p);
    total.b += f.b;
    total.grad += f.grad;
  }
  return total;
}

}  // namespace rotamag::field
