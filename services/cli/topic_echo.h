#pragma once
// `rotamag echo TOPIC`: decoded samples of any topic, its type learnt on the wire (dds_introspect.h), printed
// as JSON (one object per line, or indented with --pretty) or YAML (--yaml, one document per sample).
#include <string>

namespace rotamag::cli {

struct EchoOptions {
  std::string topic;
  int count = 0;          // stop after this many samples (0 = until --timeout or Ctrl-C)
  double timeout_s = 10;  // overall bound: discovery of the type and the samples
  bool yaml = false;
  bool pretty = false;
};

// 0: `count` samples printed (or, with count 0, the timeout reached after at least one); 3: the type could not
// be learnt or no sample came within the timeout (stderr says which); 2: a sample did not decode.
int runEcho(const EchoOptions& options);

}  // namespace rotamag::cli
