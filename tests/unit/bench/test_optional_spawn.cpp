// An optional compose service whose program cannot be executed (e.g. rotamag-localization not built, or the
// magnet rig's localization not there yet) is reported and the run goes on; a required one still ends it (exit 1).
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <vector>

#include "rotamag/bench/compose.h"
#include "rotamag/bench/log_output.h"
#include "rotamag/bench/supervisor.h"

using namespace rotamag::bench;
using namespace std::chrono_literals;

namespace {

class NullSink : public OutputSink {
 public:
  void line(const std::string&, bool, const std::string&) override {}
};

RunResult runCompose(const std::string& yaml, std::vector<std::string>& notes) {
  NullSink sink;
  SupervisorOptions opt;
  opt.poll_period = 10ms;
  opt.note = [&](const std::string& n) { notes.push_back(n); };
  Supervisor sup(parseCompose(yaml, {}, "test"), sink, opt);
  return sup.run();
}

}  // namespace

TEST(OptionalSpawn, AnOptionalServiceThatCannotStartIsReported) {
  std::vector<std::string> notes;
  const RunResult r = runCompose(R"(
services:
  missing: {command: [/nonexistent/rotamag-localization], optional: true}
  job: {command: [/bin/sh, -c, 'exit 3'], depends_on: [missing], job: true}
)",
                                 notes);
  EXPECT_EQ(r.exit_code, 3) << r.reason;  // the job ran and decided
  bool noted = false;
  for (const auto& n : notes)
    noted = noted || (n.find("optional service cannot start") != std::string::npos && n.find("continuing without it") != std::string::npos);
  EXPECT_TRUE(noted);
}

TEST(OptionalSpawn, ARequiredServiceThatCannotStartEndsTheRun) {
  std::vector<std::string> notes;
  const RunResult r = runCompose(R"(
services:
  missing: {command: [/nonexistent/rotamag-plant-sim]}
  job: {command: [/bin/sh, -c, 'exit 0'], depends_on: [missing], job: true}
)",
                                 notes);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.reason.find("cannot start service"), std::string::npos) << r.reason;
}
