#pragma once
// The drive configuration the behaviour tests were written for: they send single setpoints and then run for up
// to 0.5 s, so they take a 0.5 s watchdog and a 0.05 T/s ramp (and read both from the config). The shipped
// timing (4 setpoint periods, 0.6 T/s) has its own test: DriveController.ShippedTimingSafeWithin100ms.
#include "rotamag/drive/drive_config.h"

namespace rotamag::drive::testing {

inline DriveConfig behaviourConfig() {
  DriveConfig c;
  c.watchdog_timeout = 0.5;
  c.ramp_down_rate = 0.05;
  return c;
}

}  // namespace rotamag::drive::testing
