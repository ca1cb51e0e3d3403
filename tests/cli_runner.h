// Runs the built hvio executable (path from the HVIO_EXE compile definition) and captures its
// exit code, stdout and stderr, for end-to-end tests of the command line.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <string>

#include "test_utils.h"

namespace hvio::test {

struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline CliResult runHvio(const std::string& args) {
  TempDir capture;
  const std::string command = std::string(HVIO_EXE) + " " + args + " >" + (capture / "out") +
                              " 2>" + (capture / "err") + " </dev/null";
  const int status = std::system(command.c_str());
  CliResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = readText(capture / "out");
  result.err = readText(capture / "err");
  return result;
}

}  // namespace hvio::test
