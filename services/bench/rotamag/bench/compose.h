#pragma once
// The bench's topology file (deploy/bench.compose.yaml, format in docs/bench.md): a valid Docker Compose file
// (docs/deploy.md) that rotamag-bench also runs natively. Compose keys keep compose semantics (command,
// environment, depends_on, stop_grace_period); the bench's own settings (readiness rule, `job`, `optional`) sit
// in the `x-rotamag` extension of a service, which Docker Compose ignores. Container-only keys (image, build,
// network_mode, ipc, pid, volumes) are type-checked and ignored: natively every service already shares the
// host's network, IPC and PID namespaces. YAML merge keys (`<<: *anchor`) are resolved.
// Parsing validates everything up front (unknown keys, types, unknown dependencies, cycles) so a typo
// fails before any process starts, with the file, line and key in the message.
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "rotamag/bench/expand.h"

namespace rotamag::bench {

class ComposeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ReadySpec {
  bool topic_health = false;   // wait for a sample from this service on rotamag/health
  double delay = 0;            // [s] then wait this long (alone: a plain delay)
  double timeout = 20;         // [s] bound on the health wait
  std::string health_name;     // service name in its health samples ("" = match by PID or compose name)
};

struct ServiceSpec {
  std::string name;
  std::vector<std::string> command;               // argv, variables expanded
  std::map<std::string, std::string> environment;  // added to the launcher's environment, expanded
  std::vector<std::string> depends_on;
  ReadySpec ready;
  bool job = false;            // the bench ends when every job has exited
  bool optional = false;       // failing to start, to become ready, or exiting is reported, the run goes on
  double stop_timeout = 5.0;   // [s] SIGTERM grace before SIGKILL of the process group (stop_grace_period)
  int line = 0;                // where it was declared (messages)
};

struct ComposeFile {
  std::string origin;                  // file name (messages)
  std::vector<ServiceSpec> services;   // in file order
  const ServiceSpec* find(const std::string& name) const;
};

// Variables are looked up in `variables` first, then in the process environment.
ComposeFile parseCompose(const std::string& yaml_text, const std::map<std::string, std::string>& variables,
                         const std::string& origin = "<compose>");
ComposeFile loadCompose(const std::string& path, const std::map<std::string, std::string>& variables);

// A compose duration ("15s", "1m30s", "1.5s", "500ms", "2h"): units h, m, s, ms, us, in that order, each at
// most once. Throws std::invalid_argument naming what is wrong.
double parseComposeDuration(const std::string& text);

// Dependencies before dependents; ties keep file order. Throws ComposeError naming a cycle.
std::vector<std::string> startOrder(const ComposeFile& compose);

}  // namespace rotamag::bench
