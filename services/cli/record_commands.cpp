// rotamag record / replay / export: options and dispatch (record_commands.h).
#include "record_commands.h"

namespace rotamag::cli {

RecordCommands::RecordCommands(CLI::App& app, int argc, char** argv) {
  for (int i = 0; i < argc; ++i) record_options_.command_line += (i ? " " : "") + std::string(argv[i]);

  record_ = app.add_subcommand("record", "record rotamag topics into an MCAP file (Foxglove opens it)");
  record_->add_option("-o,--output", record_options_.output, "MCAP file to write")->required();
  record_->add_option("--topics", record_options_.topics, "topics to record (default: every rotamag/ topic discovered)");
  record_->add_option("--duration", record_options_.duration_s, "stop after this many seconds (default: Ctrl-C)")
      ->check(CLI::NonNegativeNumber);
  record_->add_option("--config", record_options_.configs, "configuration files or folders stored as metadata");
  record_->add_option("--calibration", record_options_.calibrations, "calibration files or folders stored as metadata");
  record_->add_option("--type-timeout", record_options_.type_timeout_s, "seconds to wait for a topic's type")
      ->check(CLI::Range(0.1, 600.0));

  replay_ = app.add_subcommand("replay", "publish a recording again at its pace, on its own domain");
  replay_->add_option("file", replay_options_.file, "MCAP file written by rotamag record")->required()->check(CLI::ExistingFile);
  replay_->add_option("--rate", replay_options_.rate, "speed factor (2 = twice as fast)")->check(CLI::PositiveNumber);
  replay_->add_option("--topics", replay_options_.topics, "topics to replay (default: all but actuation and clock topics)");
  replay_->add_flag("--include-actuation", replay_options_.include_actuation,
                    "also replay field/magnet setpoints, coil/motor commands and drive control");
  replay_->add_option("--domain", replay_domain_, "DDS domain to publish on (default: ROTAMAG_DOMAIN_ID + 1)")
      ->check(CLI::Range(0, 232));
  replay_->add_option("--pace", replay_pace_,
                      "'log': the recorder's receive times; 'stamp': the samples' header.stamp_ns (model time on a "
                      "simulated bench)")->check(CLI::IsMember({"log", "stamp"}));
  replay_->add_option("--match-wait", replay_options_.match_wait_s, "seconds for readers to match before the first sample")
      ->check(CLI::Range(0.0, 60.0));

  export_ = app.add_subcommand("export", "write a recorded topic's samples as CSV");
  export_->add_option("file", export_options_.file, "MCAP file written by rotamag record")->required()->check(CLI::ExistingFile);
  export_->add_option("--topic", export_options_.topic, "topic to export");
  export_->add_flag("--csv", export_options_.csv, "CSV (the only format)");
  export_->add_option("-o,--output", export_options_.output, "CSV file to write (default: stdout)");
  export_->add_option("--max-elements", export_options_.max_elements,
                      "longer arrays/sequences become one '<name>.size' column")->check(CLI::PositiveNumber);
  export_->add_flag("--list", export_options_.list, "list the recording's topics and metadata");
}

std::optional<int> RecordCommands::run() {
  if (*record_) return runRecord(record_options_);
  if (*replay_) {
    if (replay_domain_ >= 0) replay_options_.domain = replay_domain_;
    replay_options_.pace_by_stamp = replay_pace_ == "stamp";
    return runReplay(replay_options_);
  }
  if (*export_) return runExport(export_options_);
  return std::nullopt;
}

}  // namespace rotamag::cli
