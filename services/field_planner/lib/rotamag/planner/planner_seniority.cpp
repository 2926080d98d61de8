#include "rotamag/planner/planner_seniority.h"

#include <algorithm>

namespace rotamag {

uint32_t plannerOwnershipStrength(int64_t start_unix_s, bool primary) {
  // 31 bits of seconds from 2024-01-01 (68 years of starts) and the role as the lowest bit. The top value stays
  // unused: Fast DDS reads a strength of UINT32_MAX as "shared ownership".
  constexpr int64_t kEpoch = 1704067200;  // 2024-01-01T00:00:00Z
  constexpr int64_t kSpan = (int64_t{1} << 31) - 1;
  const int64_t since = std::clamp<int64_t>(start_unix_s - kEpoch, 0, kSpan - 2);
  const int64_t seniority = kSpan - 1 - since;  // in [1, kSpan - 1]
  return static_cast<uint32_t>((seniority << 1) | (primary ? 1 : 0));
}

}  // namespace rotamag
