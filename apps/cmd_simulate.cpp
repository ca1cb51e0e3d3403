#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "io/config.h"
#include "sim/simulate.h"

namespace hvio::app {
namespace {

struct SimulateOptions {
  std::string scenario;
  std::string out;
  int seed = -1;
  double duration_s = -1.0;
  std::vector<std::string> overrides;
};

void runSimulate(const SimulateOptions& options) {
  std::vector<std::string> overrides;
  if (options.seed >= 0) overrides.push_back("seed=" + std::to_string(options.seed));
  if (options.duration_s >= 0.0) {
    overrides.push_back("duration_s=" + std::to_string(options.duration_s));
  }
  overrides.insert(overrides.end(), options.overrides.begin(), options.overrides.end());
  const Config config = Config::fromFile(options.scenario, overrides);
  const sim::SimParams params = sim::loadSimParams(config.root());
  config.checkAllKeysUsed();

  // Progress only on a terminal, so that CI logs stay quiet.
  const bool tty = isatty(fileno(stderr)) != 0;
  std::function<void(size_t, size_t)> progress;
  if (tty) {
    // The rate counts from the first frame, after the scene's textures are built.
    auto first = std::make_shared<std::chrono::steady_clock::time_point>();
    progress = [first](size_t done, size_t total) {
      const auto now = std::chrono::steady_clock::now();
      if (done == 1) *first = now;
      const double elapsed = std::chrono::duration<double>(now - *first).count();
      const double rate = elapsed > 0.0 ? static_cast<double>(done - 1) / elapsed : 0.0;
      const double eta = rate > 0.0 ? static_cast<double>(total - done) / rate : 0.0;
      std::fprintf(stderr, "\rsimulate: %zu/%zu frames, %.1f frames/s, ETA %.0f s   ", done, total,
                   rate, eta);
      if (done == total) std::fprintf(stderr, "\n");
    };
  }
  sim::simulate(params, options.out, progress);
  std::cout << options.out << "\n";
}

}  // namespace

void addSimulateCommand(CLI::App& app) {
  auto options = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "simulate", "write a synthetic downward-looking stereo + IMU + RTK dataset (ASL folder)");
  cmd->add_option("--scenario", options->scenario,
                  "scenario config, e.g. configs/sim/vertical_takeoff.yaml")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", options->out, "output dataset folder")->required();
  cmd->add_option("--seed", options->seed, "random seed (config key seed)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--duration", options->duration_s,
                  "seconds to simulate (config key duration_s; 0 = whole trajectory)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--set", options->overrides, "override a config key: key=value");
  cmd->callback([options] { runSimulate(*options); });
}

}  // namespace hvio::app
