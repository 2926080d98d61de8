#include "rotamag/stepout/permanent_stepout.h"

#include "rotamag/stepout/arguments.h"
#include "rotamag/util/types.h"

namespace rotamag::stepout {

// ch.3 eq 3.
double permanentStepOutRate(double moment, double field, double rotational_drag) {
  requirePositive("moment", moment);
  requirePositive("field", field);
  requirePositive("rotational_drag", rotational_drag);
  return kMu0 * moment * field / rotational_drag;
}

}  // namespace rotamag::stepout
