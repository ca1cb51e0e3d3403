// Runs a child process (the plot script, `hvio run` from compare) and waits for it; writes a
// command line for the shell.
#pragma once

#include <string>
#include <vector>

namespace hvio::eval {

// Runs argv[0] with arguments argv[1..] (no shell) and returns its exit status: the exit code,
// 128 + signal if it was killed, 127 if it could not be started. The child's stdout goes to this
// process's stderr so that stdout stays the caller's results; discard_output sends both to
// /dev/null (probes whose failure the caller reports itself).
int runProcess(const std::vector<std::string>& argv, bool discard_output = false);

// One word for a POSIX shell: as it is when the shell would not split or expand it, else
// single-quoted, a quote inside as '\''.
std::string shellQuote(const std::string& word);
// argv as one shell command line, each word shellQuote'd.
std::string shellCommand(const std::vector<std::string>& argv);

}  // namespace hvio::eval
