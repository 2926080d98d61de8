#pragma once
// Where two hulls (or a hull and a wall) touch: closest points of segments, the gap between the surfaces and the
// contact normal. A contact is kept while the gap is below kContactBand, so the solver holds it (no chatter).
#include <vector>

#include "rotamag/contact/contact_hull.h"
#include "rotamag/contact/container.h"

namespace rotamag::contact {

constexpr double kContactBand = 1e-6;  // [m] a gap below this counts as touching

// One unilateral contact: body `a` touches body `b` (b = -1: a wall). The normal points from b into a; the point
// is on a's surface. gap < 0 is penetration.
struct Contact {
  int a = 0;
  int b = -1;
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();
  double gap = 0.0;
};

// Closest points of segments [p0, p1] and [q0, q1]: s, t in [0, 1] with the points p0 + s (p1 - p0), q0 + t (q1 - q0).
void closestSegmentPoints(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1, double& s, double& t);

// Appends the contacts (gap <= band) of capsule `c` of body `k` with wall `w`: each segment end within the band.
void wallContacts(int k, const WorldCapsule& c, const WallPlane& w, std::vector<Contact>& out,
                  double band = kContactBand);
// Appends the contact of capsules ca (body a) and cb (body b) if their gap <= band.
void pairContact(int a, const WorldCapsule& ca, int b, const WorldCapsule& cb, std::vector<Contact>& out,
                 double band = kContactBand);
// The gap between two capsules' surfaces (negative when they overlap) [m].
double capsuleGap(const WorldCapsule& ca, const WorldCapsule& cb);

}  // namespace rotamag::contact
