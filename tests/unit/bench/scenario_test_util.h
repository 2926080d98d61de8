#pragma once
// Shared by the bench's tests: the ScenarioError text a YAML scenario gives ("" if it parses), and synthetic
// ground truth sampled from a known trajectory.
#include <string>
#include <vector>

#include "rotamag/bench/metrics.h"
#include "rotamag/bench/scenario.h"

namespace rotamag::bench::testing {

inline std::string errorOf(const std::string& yaml) {
  try {
    parseScenario(yaml, "s.yaml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

// Position samples at `rate` Hz of p(t) over [t0, t1].
template <class F>
std::vector<GroundTruthSample> sampled(F p, double t0, double t1, double rate) {
  std::vector<GroundTruthSample> out;
  for (int k = 0;; ++k) {
    const double t = t0 + k / rate;
    if (t > t1 + 1e-12) break;
    GroundTruthSample s;
    s.t = t;
    s.position = p(t);
    out.push_back(s);
  }
  return out;
}

}  // namespace rotamag::bench::testing
