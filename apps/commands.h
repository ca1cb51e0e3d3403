// Each subcommand lives in its own cmd_<name>.cpp and registers itself on the root app.
// Callbacks throw hvio::InputError for bad input; main() turns it into exit code 2.
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace hvio::app {

void addSimulateCommand(CLI::App& app);
// What `hvio simulate` does: scenario config + overrides -> ASL dataset in out_dir, with progress.
void simulateScenario(const std::string& scenario, const std::vector<std::string>& overrides,
                      const std::string& out_dir);
void addRunCommand(CLI::App& app);
// argv: the whole command line, which report.html shows.
void addEvalCommand(CLI::App& app, const std::vector<std::string>& argv);
void addCompareCommand(CLI::App& app, const std::vector<std::string>& argv);
void addImportCommand(CLI::App& app);
void addDemoCommand(CLI::App& app, const std::vector<std::string>& argv);

}  // namespace hvio::app
