#pragma once
// Acknowledgements of operator commands (issue 11, docs/cli.md "Acknowledgements"): the planner and the drives
// answer each command that carries a command_id on rotamag/operator/ack (idl/operator.idl), so the operator's
// CLI reports "accepted" or "rejected: <reason>" instead of a silent "sent". One writer per service.
#include <cstdint>
#include <memory>
#include <string>

#include "rotamag/dds/node.h"
#include "rotamag/msg/operatorPubSubTypes.h"

namespace rotamag::dds {

class OperatorAckWriter {
 public:
  OperatorAckWriter(Node& node, msg::AckResponder role)
      : node_(node), role_(role), writer_(node.makeWriter<msg::OperatorAckPubSubType>(topic::kOperatorAck, "command")) {}

  // The answer to `command_id` (nothing for 0: the sender asked for none). `command` names it for the operator
  // ("velocity", "goal", "stop", ...); `reason` says why it was rejected (cut to the wire's 256 characters).
  void answer(uint64_t command_id, const std::string& command, bool accepted, const std::string& reason) {
    if (command_id == 0) return;
    msg::OperatorAck a;
    a.command_id(command_id);
    a.command(command.substr(0, 32));
    a.responder(node_.serviceName().substr(0, 48));
    a.role(role_);
    a.accepted(accepted);
    a.reason(reason.substr(0, 256));
    writer_->write(a);
  }

 private:
  Node& node_;
  msg::AckResponder role_;
  std::unique_ptr<Writer<msg::OperatorAck>> writer_;
};

}  // namespace rotamag::dds
