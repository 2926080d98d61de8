#pragma once
// The recording subcommands of `rotamag` (record, replay, export): their CLI11 options and dispatch, so main.cpp
// registers them with two lines. docs/cli.md "Recording and replay".
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "export_command.h"
#include "record_command.h"
#include "replay_command.h"

namespace rotamag::cli {

class RecordCommands {
 public:
  RecordCommands(CLI::App& app, int argc, char** argv);
  std::optional<int> run();

 private:
  CLI::App* record_ = nullptr;
  CLI::App* replay_ = nullptr;
  CLI::App* export_ = nullptr;
  RecordOptions record_options_;
  ReplayOptions replay_options_;
  int replay_domain_ = -1;
  std::string replay_pace_ = "log";
  ExportOptions export_options_;
};

}  // namespace rotamag::cli
