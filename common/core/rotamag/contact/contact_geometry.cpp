// Segment closest points and capsule contacts.
#include "rotamag/contact/contact_geometry.h"

#include <algorithm>
#include <cmath>

namespace rotamag::contact {

void closestSegmentPoints(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1, double& s, double& t) {
  // Ericson, Real-Time Collision Detection, sec. 5.1.9.
  const Vec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  constexpr double kEps = 1e-30;
  if (a <= kEps && e <= kEps) {
    s = t = 0.0;
    return;
  }
  if (a <= kEps) {
    s = 0.0;
    t = std::clamp(f / e, 0.0, 1.0);
    return;
  }
  const double c = d1.dot(r);
  if (e <= kEps) {
    t = 0.0;
    s = std::clamp(-c / a, 0.0, 1.0);
    return;
  }
  const double b = d1.dot(d2), denom = a * e - b * b;
  s = denom > kEps * a * e ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
  t = (b * s + f) / e;
  if (t < 0.0) {
    t = 0.0;
    s = std::clamp(-c / a, 0.0, 1.0);
  } else if (t > 1.0) {
    t = 1.0;
    s = std::clamp((b - c) / a, 0.0, 1.0);
  }
}

void wallContacts(int k, const WorldCapsule& c, const WallPlane& w, std::vector<Contact>& out, double band) {
  const double ga = w.normal.dot(c.a - w.point) - c.radius;
  const double gb = w.normal.dot(c.b - w.point) - c.radius;
  const bool point_hull = (c.b - c.a).squaredNorm() < 1e-24;
  if (ga <= band) out.push_back(Contact{k, -1, c.a - c.radius * w.normal, w.normal, ga});
  if (!point_hull && gb <= band) out.push_back(Contact{k, -1, c.b - c.radius * w.normal, w.normal, gb});
}

namespace {

void closest(const WorldCapsule& ca, const WorldCapsule& cb, Vec3& pa, Vec3& pb) {
  double s = 0.0, t = 0.0;
  closestSegmentPoints(ca.a, ca.b, cb.a, cb.b, s, t);
  pa = ca.a + s * (ca.b - ca.a);
  pb = cb.a + t * (cb.b - cb.a);
}

}  // namespace

double capsuleGap(const WorldCapsule& ca, const WorldCapsule& cb) {
  Vec3 pa, pb;
  closest(ca, cb, pa, pb);
  return (pa - pb).norm() - ca.radius - cb.radius;
}

void pairContact(int a, const WorldCapsule& ca, int b, const WorldCapsule& cb, std::vector<Contact>& out,
                 double band) {
  Vec3 pa, pb;
  closest(ca, cb, pa, pb);
  const Vec3 d = pa - pb;
  const double dist = d.norm();
  const double gap = dist - ca.radius - cb.radius;
  if (gap > band) return;
  // Coincident axes: any direction across a's axis separates them.
  const Vec3 n = dist > 1e-15 ? Vec3(d / dist) : Vec3((ca.b - ca.a).norm() > 0 ? (ca.b - ca.a).unitOrthogonal()
                                                                                  : Vec3::UnitX());
  out.push_back(Contact{a, b, pa - ca.radius * n, n, gap});
}

}  // namespace rotamag::contact
