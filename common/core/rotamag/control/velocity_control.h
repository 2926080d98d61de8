#pragma once
// Velocity control with gravity compensation, seed ch.2 sec.3.
// Given a desired world velocity v and the applied non-fluidic force f = W g^ (weight less buoyancy),
// find the field rotation axis x~ and rotation speed Omega such that at steady state (eq 54)
//   v = d11 (f.x~) x~ + d22 (f - (f.x~) x~) + e11 Omega x~.
#include "rotamag/util/types.h"

namespace rotamag {

// The three mobility parameters the algorithm needs (eq 41, helix frame): d11 = 1/a11, d22 = 1/a22,
// e11 = -b11/a11 (sec.4.3).
struct HelicalMobility {
  double d11 = 0;   // [m/(N s)]
  double d22 = 0;   // [m/(N s)]
  double e11 = 0;   // [m]

  static HelicalMobility fromResistance(double a11, double a22, double b11);
};

struct HelicalVelocitySolution {
  Vec3 axis = Vec3::UnitZ();              // x~, unit
  double omega = 0;                       // Omega >= 0 [rad/s]
  Vec3 angular_velocity = Vec3::Zero();   // Omega x~ : the unique part of the answer
  bool axis_arbitrary = false;            // v = d22 f exactly: any axis normal to g with Omega = 0 works
};

// Solves eq 54 for (x~, Omega). Valid for every direction (up, down, vertical, horizontal, descents slower
// or faster than free sinking). gravity_direction need not be unit; weight >= 0 [N].
HelicalVelocitySolution solveHelicalVelocity(const Vec3& velocity, const Vec3& gravity_direction, double weight,
                                             const HelicalMobility& mobility);

// The signed Omega that brings eq 54 closest to `velocity` (least squares) with the rotation axis held at
// `axis` (unit): Omega = (v.x~ - d11 f.x~) / e11, eq 54 projected on x~. Exact (zero residual) when `axis` is
// +-(v - d22 f)^; otherwise the residual is the part of v - d22 f normal to the axis. Used while the axis is
// still turning, and at the non-unique point v = d22 f, where every axis solves eq 54 with this Omega.
double helicalOmegaForAxis(const Vec3& velocity, const Vec3& axis, const Vec3& gravity_direction, double weight,
                           const HelicalMobility& mobility);

// Forward model, eq 54: velocity produced by rotation about `axis` at `omega`.
Vec3 helicalVelocity(const Vec3& axis, double omega, const Vec3& gravity_direction, double weight,
                     const HelicalMobility& mobility);

// The seed's printed algorithm (eqs 44-47, 58-60) as printed, for comparison in tests and docs.
HelicalVelocitySolution solveHelicalVelocityPrinted(const Vec3& velocity, const Vec3& gravity_direction,
                                                    double weight, const HelicalMobility& mobility);

}  // namespace rotamag
