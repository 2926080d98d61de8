// rotamag topics / echo / hz: options and dispatch (monitor_commands.h).
#include "monitor_commands.h"

namespace rotamag::cli {

MonitorCommands::MonitorCommands(CLI::App& app) {
  topics_ = app.add_subcommand("topics", "participants, topics, types and writers/readers per host (DDS discovery)");
  topics_->add_option("--wait", topics_options_.wait_s, "seconds of discovery before listing")->check(CLI::Range(0.0, 600.0));
  topics_->add_flag("--json", topics_options_.json, "JSON instead of a table");

  echo_ = app.add_subcommand("echo", "print decoded samples of any topic (type from TypeObject/TypeLookup)");
  echo_->add_option("topic", echo_options_.topic, "topic name, e.g. rotamag/coil/state")->required();
  echo_->add_option("-n,--count", echo_options_.count, "stop after N samples (0 = until --timeout)")->check(CLI::NonNegativeNumber);
  echo_->add_option("--timeout", echo_options_.timeout_s, "give up after this many seconds (type discovery included)")
      ->check(CLI::Range(0.1, 86400.0));
  echo_->add_flag("--yaml", echo_options_.yaml, "YAML documents instead of JSON lines");
  echo_->add_flag("--pretty", echo_options_.pretty, "indented JSON");

  hz_ = app.add_subcommand("hz", "rate, jitter and lost samples of a topic (RTPS sequence numbers)");
  hz_->add_option("topic", hz_options_.topic, "topic name")->required();
  hz_->add_option("--window", hz_options_.window_s, "seconds measured from the first sample")->check(CLI::Range(0.1, 3600.0));
  hz_->add_option("--timeout", hz_options_.timeout_s, "seconds to wait for the type and the first sample")
      ->check(CLI::Range(0.1, 86400.0));
  hz_->add_flag("--json", hz_options_.json, "JSON instead of text");
}

std::optional<int> MonitorCommands::run() const {
  if (*topics_) return runTopics(topics_options_);
  if (*echo_) return runEcho(echo_options_);
  if (*hz_) return runHz(hz_options_);
  return std::nullopt;
}

}  // namespace rotamag::cli
