#pragma once
// Unilateral, frictionless contact as a constraint (not a penalty spring): the normal contact forces N_i >= 0 are
// solved so that no touching pair approaches, with the penetration relaxed at a rate lambda:
//   u_i >= -lambda gap_i,   N_i >= 0,   N_i (u_i + lambda gap_i) = 0           (Signorini, per contact)
// where u_i is the normal relative velocity at contact i. At low Reynolds number a body's twist is a function of
// its loads alone (no inertia), so u = b + G N with b the velocities without contact and G the contacts' mutual
// mobility ("Delassus") matrix; G is probed from the body's own twist law (the device type's mobility, its rolling
// contact with the floor), which is linear in the loads within one contact branch. Solved by projected
// Gauss-Seidel. Tangential friction at walls and between devices is left out (lubricated by the fluid film);
// the no-slip rolling of rolling devices on the floor is their own model's (rotamag/device).
// Allocation-free once reserve()d.
#include <algorithm>
#include <cmath>
#include <vector>

#include "rotamag/contact/contact_geometry.h"

namespace rotamag::contact {

// A body's non-contact loads, world frame: force, torque about its origin.
struct BodyLoad {
  Vec3 origin = Vec3::Zero();
  Vec3 force = Vec3::Zero();
  Vec3 torque = Vec3::Zero();
};

struct BodyTwist {
  Vec3 v = Vec3::Zero();      // of the origin [m/s]
  Vec3 omega = Vec3::Zero();  // [rad/s]
};

class ContactSolver {
 public:
  static constexpr int kMaxIterations = 200;

  void reserve(int bodies, int contacts) {
    base_.reserve(static_cast<std::size_t>(bodies));
    resp_.reserve(2 * static_cast<std::size_t>(contacts));
    N_.reserve(static_cast<std::size_t>(contacts));
    b_.reserve(static_cast<std::size_t>(contacts));
    G_.reserve(static_cast<std::size_t>(contacts) * static_cast<std::size_t>(contacts));
  }

  // Adds the solved contact forces (and their torques) to `loads`; `twist(k, force, torque)` is body k's world
  // twist under those loads. Returns the number of contacts that carry a force. `N()` holds the forces [N].
  template <class TwistFn>
  int solve(const std::vector<Contact>& contacts, std::vector<BodyLoad>& loads, TwistFn&& twist, double relaxation) {
    const std::size_t n = contacts.size();
    N_.assign(n, 0.0);
    if (n == 0) return 0;
    base_.resize(loads.size());
    for (std::size_t k = 0; k < loads.size(); ++k) base_[k] = BodyTwist{};
    // Base twists of the bodies in contact; probed responses to each contact's unit force on each of its bodies.
    for (const Contact& c : contacts) {
      base_[c.a] = twist(c.a, loads[c.a].force, loads[c.a].torque);
      if (c.b >= 0) base_[c.b] = twist(c.b, loads[c.b].force, loads[c.b].torque);
    }
    resp_.resize(2 * n);
    for (std::size_t j = 0; j < n; ++j) {
      const Contact& c = contacts[j];
      resp_[2 * j] = probe(c.a, +1.0, c, loads, twist);
      resp_[2 * j + 1] = c.b >= 0 ? probe(c.b, -1.0, c, loads, twist) : BodyTwist{};
    }
    // b_i and G_ij.
    b_.resize(n);
    G_.resize(n * n);
    for (std::size_t i = 0; i < n; ++i) {
      const Contact& ci = contacts[i];
      b_[i] = normalVelocity(ci, ci.a, +1.0, base_[ci.a], loads) +
              (ci.b >= 0 ? normalVelocity(ci, ci.b, -1.0, base_[ci.b], loads) : 0.0);
      for (std::size_t j = 0; j < n; ++j) {
        const Contact& cj = contacts[j];
        double g = 0.0;
        for (int side = 0; side < 2; ++side) {
          const int body = side == 0 ? cj.a : cj.b;
          if (body < 0) continue;
          if (body == ci.a) g += normalVelocity(ci, body, +1.0, resp_[2 * j + side], loads);
          if (body == ci.b) g += normalVelocity(ci, body, -1.0, resp_[2 * j + side], loads);
        }
        G_[i * n + j] = g;
      }
    }
    // Projected Gauss-Seidel on u = b + G N >= -lambda gap, N >= 0.
    double scale = 0.0;
    for (std::size_t i = 0; i < n; ++i) scale = std::max(scale, std::abs(b_[i]) + relaxation * std::abs(contacts[i].gap));
    for (int it = 0; it < kMaxIterations; ++it) {
      double change = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        const double gii = G_[i * n + i];
        if (!(gii > 0.0)) continue;  // the body's own model holds this direction (e.g. a rolling device's floor)
        double u = b_[i];
        for (std::size_t j = 0; j < n; ++j) u += G_[i * n + j] * N_[j];
        const double target = -relaxation * contacts[i].gap;
        const double next = std::max(0.0, N_[i] + (target - u) / gii);
        change = std::max(change, std::abs(next - N_[i]) * gii);
        N_[i] = next;
      }
      if (change <= 1e-12 * scale + 1e-300) break;
    }
    int active = 0;
    for (std::size_t j = 0; j < n; ++j) {
      if (!(N_[j] > 0.0)) continue;
      ++active;
      const Contact& c = contacts[j];
      addForce(loads[c.a], c.point, N_[j] * c.normal);
      if (c.b >= 0) addForce(loads[c.b], c.point, -N_[j] * c.normal);
    }
    return active;
  }

  const std::vector<double>& N() const { return N_; }

 private:
  static void addForce(BodyLoad& l, const Vec3& point, const Vec3& f) {
    l.force += f;
    l.torque += (point - l.origin).cross(f);
  }
  // sigma n . (v + omega x (p - x)) of body k's twist t at the contact point.
  static double normalVelocity(const Contact& c, int k, double sigma, const BodyTwist& t,
                               const std::vector<BodyLoad>& loads) {
    return sigma * c.normal.dot(t.v + t.omega.cross(c.point - loads[k].origin));
  }
  template <class TwistFn>
  BodyTwist probe(int k, double sigma, const Contact& c, const std::vector<BodyLoad>& loads, TwistFn& twist) {
    const BodyLoad& l = loads[k];
    // The twist law is linear within a contact branch; a probe small against the loads stays in it.
    const double s = std::max(1e-3 * l.force.norm(), 1e-12);
    const Vec3 f = sigma * s * c.normal;
    const BodyTwist t = twist(k, Vec3(l.force + f), Vec3(l.torque + (c.point - l.origin).cross(f)));
    return BodyTwist{(t.v - base_[k].v) / s, (t.omega - base_[k].omega) / s};
  }

  std::vector<BodyTwist> base_;
  std::vector<BodyTwist> resp_;
  std::vector<double> N_, b_, G_;
};

}  // namespace rotamag::contact
