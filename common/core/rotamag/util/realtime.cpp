#include "rotamag/util/realtime.h"

#include <sched.h>
#include <sys/mman.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace rotamag {

bool tryRealtime(int priority, std::string& why) {
  sched_param p{};
  p.sched_priority = std::clamp(priority, sched_get_priority_min(SCHED_FIFO), sched_get_priority_max(SCHED_FIFO));
  if (sched_setscheduler(0, SCHED_FIFO, &p) != 0) {
    why = std::string("SCHED_FIFO not permitted: ") + std::strerror(errno) +
          " (needs CAP_SYS_NICE or an rtprio limit in /etc/security/limits.conf)";
    return false;
  }
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    why = std::string("SCHED_FIFO set, but mlockall failed: ") + std::strerror(errno);
    return true;
  }
  why.clear();
  return true;
}

}  // namespace rotamag
