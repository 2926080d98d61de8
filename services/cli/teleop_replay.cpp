#include "teleop_replay.h"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include <linux/input-event-codes.h>

namespace rotamag::teleop {

EventRecording parseEventRecording(std::istream& in, const std::string& source) {
  EventRecording rec;
  std::string line;
  int n = 0;
  auto fail = [&](const std::string& why) {
    throw std::invalid_argument(source + ":" + std::to_string(n) + ": " + why + " (line '" + line + "')");
  };
  while (std::getline(in, line)) {
    ++n;
    std::istringstream ls(line);
    std::string first;
    if (!(ls >> first) || first[0] == '#') continue;
    std::string rest;
    try {
      if (first == "axis") {
        std::string code;
        AxisRange r;
        if (!(ls >> code >> r.minimum >> r.maximum)) fail("expected 'axis ABS_<NAME> <min> <max>'");
        if (r.maximum <= r.minimum) fail("empty axis range");
        rec.axes[eventCodeFromName(EV_ABS, code)] = r;
      } else {
        InputEvent e;
        std::size_t used = 0;
        e.time = std::stod(first, &used);
        if (used != first.size() || !std::isfinite(e.time) || e.time < 0) fail("time must be a number of seconds >= 0");
        std::string type, code;
        if (!(ls >> type >> code >> e.value)) fail("expected '<t> <EV_TYPE> <CODE> <value>'");
        e.type = eventTypeFromName(type);
        e.code = eventCodeFromName(e.type, code);
        if (!rec.events.empty() && e.time < rec.events.back().time) fail("events out of time order");
        rec.events.push_back(e);
      }
      if (ls >> rest && rest[0] != '#') fail("unexpected '" + rest + "'");
    } catch (const std::invalid_argument& e) {
      if (std::string(e.what()).rfind(source, 0) == 0) throw;
      fail(e.what());
    }
  }
  return rec;
}

EventRecording loadEventRecording(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::invalid_argument(path + ": cannot open the event recording");
  return parseEventRecording(f, path);
}

void writeAxisLine(std::ostream& out, uint16_t code, const AxisRange& r) {
  out << "axis " << eventCodeName(EV_ABS, code) << " " << r.minimum << " " << r.maximum << "\n";
}

void writeEventLine(std::ostream& out, const InputEvent& e) {
  out << std::fixed << std::setprecision(6) << e.time << " " << eventTypeName(e.type) << " "
      << eventCodeName(e.type, e.code) << " " << e.value << "\n";
}

ReplaySource::ReplaySource(EventRecording recording, Clock& clock, std::string name)
    : rec_(std::move(recording)), clock_(clock), name_(std::move(name)) {}

InputEventSource::Status ReplaySource::next(int64_t deadline_ns, InputEvent& event) {
  if (!started_) {
    started_ = true;
    start_ns_ = clock_.nowNs();
  }
  int64_t until = deadline_ns;
  if (index_ < rec_.events.size()) until = std::min(until, start_ns_ + secondsToNs(rec_.events[index_].time));
  if (clock_.nowNs() < until && !clock_.sleepUntil(until)) return Status::kTimeout;  // woken early
  if (index_ < rec_.events.size() && clock_.nowNs() >= start_ns_ + secondsToNs(rec_.events[index_].time)) {
    event = rec_.events[index_++];
    return Status::kEvent;
  }
  return Status::kTimeout;
}

AxisRange ReplaySource::axisRange(uint16_t code) const {
  auto it = rec_.axes.find(code);
  if (it == rec_.axes.end())
    throw std::invalid_argument("the recording has no 'axis " + eventCodeName(EV_ABS, code) + " <min> <max>' line");
  return it->second;
}

}  // namespace rotamag::teleop
