#pragma once
// `rotamag stats`: Fast DDS statistics on demand (docs/cli.md "stats", docs/dds.md "Statistics"). Subscribes to the
// statistics topics the services publish when started with ROTAMAG_DDS_STATISTICS=1, maps each reporting entity to
// its topic through discovery, and prints per-topic throughput, sample rate, latency and repairs over one window.
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

namespace rotamag::cli {

struct StatsOptions {
  double window_s = 10;  // statistics DataWriters are pull-mode: a report reaches a reader on the writer's heartbeat
  std::string topic;     // only this topic (empty: every topic that reported)
  bool json = false;
};

// 0: some topic reported; 3: no statistics arrived within the window (services without ROTAMAG_DDS_STATISTICS).
int runStats(const StatsOptions& options);

class StatsCommand {
 public:
  explicit StatsCommand(CLI::App& app);
  std::optional<int> run() const;  // the exit code if `stats` was given

 private:
  CLI::App* stats_ = nullptr;
  StatsOptions options_;
};

}  // namespace rotamag::cli
