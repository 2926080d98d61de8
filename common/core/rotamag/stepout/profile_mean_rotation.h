#pragma once
// Mean rotation rate under a general periodic lag-rate profile theta' = f(alpha) = tau(alpha) / c (the 1-DOF
// model of seed ch.3 eq 2 without assuming tau is a pure sine, e.g. a soft body between the saturation regimes,
// where eq 5 is only approximate). If omega_h - f(alpha) has a root the body locks to the field (mean = omega_h);
// otherwise alpha slips one period P in T = ∫_0^P d alpha / (omega_h - f(alpha)) and the mean is omega_h - P / T.
// T by adaptive Simpson quadrature (refined where 1 / alpha' peaks near step-out or f has a kink). A root of
// alpha' is found only where the quadrature samples; when the profile's maximum is known, compare with it first
// (softMeanRotationRate does).
#include <functional>

#include "rotamag/stepout/soft_body.h"

namespace rotamag::stepout {

// f: body rate [rad/s] vs lag [rad], period P > 0 in alpha; field_rate omega_h >= 0.
double profileMeanRotationRate(const std::function<double(double)>& f, double period, double field_rate);

// The soft body's own profile: f(alpha) = softMagneticTorque(body, field, alpha) / rotational_drag, P = pi.
double softMeanRotationRate(const SoftBody& body, double field, double rotational_drag, double field_rate);

}  // namespace rotamag::stepout
