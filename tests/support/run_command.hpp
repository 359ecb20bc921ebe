#pragma once
/// Runs a shell command for the CLI tests and returns its exit code and output (stdout and
/// stderr together). A command killed by signal N reports 128 + N, as a shell does.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace pebsim::testing {

struct CommandResult {
  int exit_code;
  std::string output;
};

inline CommandResult run_command(const std::string& command) {
  std::FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  std::string out;
  std::array<char, 512> buf{};
  while (pipe && std::fgets(buf.data(), buf.size(), pipe)) out += buf.data();
  const int status = pipe ? pclose(pipe) : -1;
  if (WIFSIGNALED(status)) return {128 + WTERMSIG(status), out};
  return {WEXITSTATUS(status), out};
}

}  // namespace pebsim::testing
