#pragma once
// The planner's answer to an operator command (issue 11): accepted, or rejected with the reason. The planner's
// main publishes it on rotamag/operator/ack (idl/operator.idl) for commands that carry a command_id; the library
// stays DDS-free.
#include <string>
#include <utility>

namespace rotamag {

struct CommandResult {
  bool accepted = false;
  std::string reason;  // why it was rejected (empty when accepted)

  static CommandResult accept() { return {true, {}}; }
  static CommandResult reject(std::string why) { return {false, std::move(why)}; }
  explicit operator bool() const { return accepted; }
};

}  // namespace rotamag
