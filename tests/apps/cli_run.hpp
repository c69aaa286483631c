#pragma once
// Runs the `mloco` binary of this build as a user would, for the CLI tests.
#include <sys/wait.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <string>

namespace mloco::testing {

struct CliRun {
  int code = -1;         ///< exit code, 128 + signal when killed
  std::string output;    ///< stdout, and stderr unless dropped
  double seconds = 0.0;  ///< wall time
};

/// `mloco ARGS` with stdin closed, killed after `timeout_s` (exit 137) so a hang fails the test.
inline CliRun runMloco(const std::string& args, bool with_stderr = true, int timeout_s = 600) {
  const std::string command = "timeout -s KILL " + std::to_string(timeout_s) + " " +
                              std::string(MLOCO_BINARY_DIR) + "/bin/mloco " + args + " </dev/null" +
                              (with_stderr ? " 2>&1" : " 2>/dev/null");
  CliRun run;
  const auto start = std::chrono::steady_clock::now();
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return run;
  std::array<char, 4096> buffer;
  while (fgets(buffer.data(), buffer.size(), pipe)) run.output += buffer.data();
  const int status = pclose(pipe);
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return run;
}

}  // namespace mloco::testing
