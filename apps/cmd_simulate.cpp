#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "apps/progress.h"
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
  simulateScenario(options.scenario, overrides, options.out);
  std::cout << options.out << "\n";
}

}  // namespace

void simulateScenario(const std::string& scenario, const std::vector<std::string>& overrides,
                      const std::string& out_dir) {
  Progress progress("simulate", "frames");
  sim::simulate(sim::loadScenario(scenario, overrides), out_dir, progress.callback());
}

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
