#pragma once
// `rotamag record`: every rotamag topic discovered (or the --topics given) into one MCAP file
// (rotamag/record/mcap_writer.h): a channel per topic with the omgidl schema of its type from the project's IDL
// and its DDS type (record_types.h), each sample's serialized payload exactly as sent, log time = receive time,
// publish time = the source time stamp, and as metadata the rotamag version, the domain and the configuration
// and calibration files given. Topics that appear later (a service started after the recorder) are added
// while recording. docs/recording.md.
#include <string>
#include <vector>

namespace rotamag::cli {

struct RecordOptions {
  std::string output;                    // the .mcap file
  std::vector<std::string> topics;       // empty: every topic whose name starts with "rotamag/"
  double duration_s = 0;                 // 0: until SIGINT/SIGTERM
  std::vector<std::string> configs;      // files or folders (their regular files) stored as "config" metadata
  std::vector<std::string> calibrations; // ... as "calibration" metadata
  double type_timeout_s = 5;             // per topic: how long to wait for its type (TypeObject/TypeLookup)
  std::string command_line;              // stored in the "rotamag" metadata record
};

// 0: recorded and closed; 1: the file could not be written; 2: bad options (a --config path that is missing).
// On exit prints, per topic: messages, bytes and samples lost (gaps in the writers' RTPS sequence numbers).
int runRecord(const RecordOptions& options);

}  // namespace rotamag::cli
