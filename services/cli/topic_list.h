#pragma once
// `rotamag topics`: participants by host, and every topic with its type(s) and its writers/readers per host,
// from builtin discovery after a bounded wait (dds_introspect.h).
#include <string>

namespace rotamag::cli {

struct TopicsOptions {
  double wait_s = 2;  // discovery time: announcements come every 1 s in the project's profiles
  bool json = false;
};

int runTopics(const TopicsOptions& options);

}  // namespace rotamag::cli
