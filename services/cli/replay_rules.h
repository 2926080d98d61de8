#pragma once
// What `rotamag replay` publishes, where, and with which QoS (docs/recording.md "Replay rules").
#include <optional>
#include <string>

namespace rotamag::cli {

// Field and magnet setpoints, coil and motor (magnet) commands and drive enable/stop: replaying them would move
// real hardware, so only --include-actuation does.
bool isActuationTopic(const std::string& topic);

// The simulated clock's lock-step protocol (ticks and acks): not data; replayed only when named in --topics.
bool isClockTopic(const std::string& topic);

// The domain replay publishes on: --domain if given, else ROTAMAG_DOMAIN_ID + 1, so a replay never feeds the
// running bench by accident. Throws std::invalid_argument if the result is outside 0..232.
int replayDomain(std::optional<int> option, int environment_domain);

// The project QoS role (rotamag/dds/node.h) a replayed topic's writer takes, from the recorded writers' QoS:
// frames "frame", clock topics "clock", operator commands and answers "command", other transient-local ones
// "state", the setpoint topics "setpoint", other reliable ones "command", the rest "stream". Readers of the services match it as they match the original writers.
// Operator commands and their answers (velocity, goal, drive control, magnet task, operator ack). Replayed as new
// commands: stamped now and numbered 1, 2, ... by the one replay writer, as services act only on commands written
// after they started and with a rising header.seq per writer (rotamag/dds/node.h, sequence_guard.h).
bool isOperatorCommandTopic(const std::string& topic);

std::string replayRole(const std::string& topic, bool reliable, bool transient_local);

}  // namespace rotamag::cli
