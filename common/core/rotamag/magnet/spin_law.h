#pragma once
// Ch.5 open-loop spin law that keeps the device lagging the field by 90° (seed ch.5 eqs 1-3).
// Frame of ch.5 fig.2: device on the actuator's +z axis at distance d, actuator spinning about +x,
// M(theta) = |M| [0, -sin theta, cos theta]  =>  B = mu0 |M| / (4 pi d^3) [0, sin theta, 2 cos theta] (eq 1).
// Field and device angles are measured from +z toward +y; lag alpha = field angle - device angle.
#include "rotamag/util/types.h"

namespace rotamag::magnet {

// theta_dot = K_hat (1 + 3 cos^2 theta)^(3/2) [rad/s]   (ch.5 eq 3).
double spinLawRate(double k_hat, double theta);

// ∫_0^{2pi} (1 + 3 cos^2 theta)^(-3/2) dtheta = 2 E(m = 3/4) = 2.42211...  (closed form of the eq 3 period).
double spinLawPeriodIntegral();

// Period of one actuator revolution under eq 3 [s], and its mean frequency 1/period [Hz] (= 0.4129 K_hat).
double spinLawPeriod(double k_hat);
double spinLawMeanFrequency(double k_hat);

// K = mu0 |m| |M| / (8 pi d^3 c) [rad/s]   (ch.5 eq 3). c: rotational drag [N m s].
double speedCoefficient(double m_d_norm, double m_a_norm, double distance, double c);

// Field angle psi(theta) from +z toward +y, continuous in theta: psi = theta - atan(sin cos / (1 + cos^2))
// (equals atan2(sin theta, 2 cos theta) mod 2 pi; from eq 1).
double spinLawFieldAngle(double theta);

// Steady lag under eq 3 with K_hat in place of K: asin(K_hat / K) if K_hat <= K; NaN if K_hat > K (no steady
// state, the device steps out). From eq 2: d alpha/dt = 2 sqrt(1 + 3 cos^2 theta) (K_hat - K sin alpha).
double spinLawSteadyLag(double k_hat, double k);

struct SpinLawLagResult {
  double final_lag = 0.0;  // [rad], unwrapped
  double min_lag = 0.0;
  double max_lag = 0.0;
  bool stepped_out = false;  // lag drifted more than a full turn from its initial value
  double actuator_revolutions = 0.0;
};

// Integrate (theta, device angle) with fixed-step RK4 for `duration` seconds, step dt [s]:
// theta' = K_hat (1 + 3 cos^2)^(3/2) (eq 3), c phi' = |m||B| sin(psi - phi) i.e.
// phi' = 2 K sqrt(1 + 3 cos^2 theta) sin(psi - phi) (eq 2 with eq 1). Starts at theta = 0.
SpinLawLagResult simulateSpinLawLag(double k_hat, double k, double initial_lag, double duration, double dt);

}  // namespace rotamag::magnet
