#pragma once
// A device's own calibration: the distance it moves forward per revolution of its body (seed ch.3: "a
// microrobot's spatial velocity is generally assumed to be proportional to its rotational frequency"; the two
// rolling devices of fig. 4-5 differ by 9.9 % in it). Forward velocity = k * mean rate / (2 pi), so forward-
// velocity ratios are rotation ratios (eqs 5-7) times k_2 / k_1.

namespace rotamag::stepout {

// k [m/rev] from a speed [m/s] measured while the body turns with the field (omega_h <= omega_so) at
// field_rate [rad/s] > 0: k = 2 pi speed / omega_h.
double distancePerRevolution(double speed, double field_rate);

// speed = k * mean_rotation_rate / (2 pi) [m/s]; mean rate [rad/s] >= 0, k [m/rev] > 0.
double forwardVelocity(double mean_rotation_rate, double distance_per_revolution);

// (k_2 mean_2) / (k_1 mean_1) at field rate omega_h > 0, with eq 5 for each body's mean rate.
double velocityRatio(double field_rate, double stepout_1, double stepout_2, double distance_per_revolution_1,
                     double distance_per_revolution_2);

}  // namespace rotamag::stepout
