#pragma once
// The monitoring subcommands of `rotamag` (topics, echo, hz): their CLI11 options and dispatch, so main.cpp
// registers them with two lines. docs/cli.md "Monitoring".
#include <optional>

#include <CLI/CLI.hpp>

#include "topic_echo.h"
#include "topic_hz.h"
#include "topic_list.h"

namespace rotamag::cli {

class MonitorCommands {
 public:
  explicit MonitorCommands(CLI::App& app);
  // The exit code of the monitoring subcommand that was given, or std::nullopt if none was.
  std::optional<int> run() const;

 private:
  CLI::App* topics_ = nullptr;
  CLI::App* echo_ = nullptr;
  CLI::App* hz_ = nullptr;
  TopicsOptions topics_options_;
  EchoOptions echo_options_;
  HzOptions hz_options_;
};

}  // namespace rotamag::cli
