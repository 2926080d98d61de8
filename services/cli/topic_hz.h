#pragma once
// `rotamag hz TOPIC`: a topic's rate, jitter and lost samples over one window, per writer (topic_rate.h).
#include <string>

namespace rotamag::cli {

struct HzOptions {
  std::string topic;
  double window_s = 5;    // measured from the first sample received
  double timeout_s = 10;  // bound on learning the type and the first sample
  bool json = false;
};

// 0: a rate was measured (two samples or more); 3: no type, or fewer than two samples, within the bounds.
int runHz(const HzOptions& options);

}  // namespace rotamag::cli
