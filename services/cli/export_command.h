#pragma once
// `rotamag export FILE --topic T --csv`: the samples of one recorded topic as CSV (export_csv.h), decoded with
// the DDS type recorded in the channel (record_types.h, rotamag/dds/cdr_decode.h); columns log_time_ns
// (receive time), publish_time_ns (source time stamp), then the flattened fields. `--list` names the topics.
#include <string>

namespace rotamag::cli {

struct ExportOptions {
  std::string file;
  std::string topic;
  std::string output;       // "" = stdout
  bool csv = true;
  bool list = false;        // list the recording's topics (message counts, types) instead
  size_t max_elements = 64; // longer arrays/sequences -> one "<name>.size" column
};

// 0: written; 2: bad arguments (no such topic, not a recording); 3: a sample did not decode.
int runExport(const ExportOptions& options);

}  // namespace rotamag::cli
