// Runs the built hvio executable (path from the HVIO_EXE compile definition), or a script, and
// captures its exit code, stdout and stderr, for end-to-end tests of the command line.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "test_utils.h"

namespace hvio::test {

struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

// Runs a shell command line.
inline CliResult runCommand(const std::string& command_line) {
  TempDir capture;
  const std::string command =
      command_line + " >" + (capture / "out") + " 2>" + (capture / "err") + " </dev/null";
  const int status = std::system(command.c_str());
  CliResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = readText(capture / "out");
  result.err = readText(capture / "err");
  return result;
}

inline CliResult runHvio(const std::string& args) {
  return runCommand(std::string(HVIO_EXE) + " " + args);
}

// The same with one argument per element, each passed as it is (single-quoted for the shell).
inline CliResult runHvio(const std::vector<std::string>& args) {
  std::string line;
  for (const std::string& a : args) {
    std::string quoted = "'";
    for (const char c : a) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    line += (line.empty() ? "" : " ") + quoted + "'";
  }
  return runHvio(line);
}

}  // namespace hvio::test
