#include "rotamag/stepout/distance_per_revolution.h"

#include "rotamag/stepout/arguments.h"
#include "rotamag/stepout/rotation_ratio.h"
#include "rotamag/util/types.h"

namespace rotamag::stepout {

double distancePerRevolution(double speed, double field_rate) {
  requireNonNegative("speed", speed);
  requirePositive("field_rate", field_rate);
  return 2.0 * kPi * speed / field_rate;
}

double forwardVelocity(double mean_rotation_rate, double distance_per_revolution) {
  requireNonNegative("mean_rotation_rate", mean_rotation_rate);
  requirePositive("distance_per_revolution", distance_per_revolution);
  return distance_per_revolution * mean_rotation_rate / (2.0 * kPi);
}

double velocityRatio(double field_rate, double stepout_1, double stepout_2, double distance_per_revolution_1,
                     double distance_per_revolution_2) {
  requirePositive("distance_per_revolution_1", distance_per_revolution_1);
  requirePositive("distance_per_revolution_2", distance_per_revolution_2);
  return distance_per_revolution_2 / distance_per_revolution_1 * rotationRatio(field_rate, stepout_1, stepout_2);
}

}  // namespace rotamag::stepout
