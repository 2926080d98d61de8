#pragma once
// Argument checks for the step-out calculators: bad input throws std::invalid_argument naming the argument,
// and nothing is computed from it.
#include <cmath>
#include <stdexcept>
#include <string>

namespace rotamag::stepout {

inline void requireFinite(const char* name, double x) {
  if (!std::isfinite(x)) throw std::invalid_argument(std::string("'") + name + "' must be a finite number");
}

inline void requirePositive(const char* name, double x) {
  requireFinite(name, x);
  if (!(x > 0.0)) throw std::invalid_argument(std::string("'") + name + "' must be > 0");
}

inline void requireNonNegative(const char* name, double x) {
  requireFinite(name, x);
  if (!(x >= 0.0)) throw std::invalid_argument(std::string("'") + name + "' must be >= 0");
}

}  // namespace rotamag::stepout
