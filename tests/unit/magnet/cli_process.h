#pragma once
// Runs the `rotamag` CLI (built next to the tests, ROTAMAG_TEST_BIN_DIR) as a process with stdin from a string,
// capturing exit code, stdout and stderr. Tests using it skip when the binary is not part of the build.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace rotamag::test {

struct CliRun {
  int exit_code = -1;
  std::string out, err;
};

inline std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

inline std::string scratchPath(const std::string& name) {
  return ::testing::TempDir() + "rotamag_" + std::to_string(::getpid()) + "_" + name;
}

inline bool cliAvailable() {
#ifdef ROTAMAG_TEST_BIN_DIR
  return ::access(ROTAMAG_TEST_BIN_DIR "/rotamag", X_OK) == 0;
#else
  return false;
#endif
}

// args: appended to the command line as given (the caller quotes); stdin_text: written to a file and redirected.
inline CliRun runCli(const std::string& args, const std::string& stdin_text) {
  CliRun r;
#ifdef ROTAMAG_TEST_BIN_DIR
  const std::string in = scratchPath("stdin"), out = scratchPath("stdout"), err = scratchPath("stderr");
  std::ofstream(in) << stdin_text;
  const std::string cmd = std::string(ROTAMAG_TEST_BIN_DIR) + "/rotamag " + args + " < '" + in + "' > '" + out +
                          "' 2> '" + err + "'";
  const int status = std::system(cmd.c_str());
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  std::remove(in.c_str());
  std::remove(out.c_str());
  std::remove(err.c_str());
#else
  (void)args;
  (void)stdin_text;
#endif
  return r;
}

}  // namespace rotamag::test
