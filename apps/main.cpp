// hvio command line: parse, call the library, report. Exit codes: 0 success, 2 bad usage or bad
// input (one message naming file, line and field), 1 any other failure.
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "apps/commands.h"
#include "core/error.h"
#include "core/version.h"

int main(int argc, char** argv) {
  // Logs go to stderr; stdout is for results (tables, paths).
  spdlog::set_default_logger(spdlog::stderr_color_mt("hvio"));
  spdlog::set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");

  CLI::App app{"hvio: homography-initialized stereo VIO for a downward-looking MAV camera"};
  app.require_subcommand(1);
  app.set_version_flag(
      "--version", std::string("hvio ") + hvio::kVersion + " (git " + hvio::gitRevision() + ")");
  bool verbose = false;
  bool quiet = false;
  app.add_flag("-v,--verbose", verbose, "debug logging");
  app.add_flag("-q,--quiet", quiet, "warnings and errors only");
  app.parse_complete_callback([&] {
    if (verbose) spdlog::set_level(spdlog::level::debug);
    if (quiet) spdlog::set_level(spdlog::level::warn);
  });
  hvio::app::addSimulateCommand(app);
  hvio::app::addRunCommand(app);
  const std::vector<std::string> command_line(argv, argv + argc);
  hvio::app::addEvalCommand(app, command_line);
  hvio::app::addCompareCommand(app, command_line);
  hvio::app::addImportCommand(app);
  hvio::app::addDemoCommand(app, command_line);

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  } catch (const hvio::InputError& e) {
    std::cerr << "hvio: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "hvio: failed: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
