#include <algorithm>
#include <fstream>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <thread>

#include "apps/commands.h"
#include "apps/eval_flags.h"
#include "estimator/estimator_params.h"
#include "eval/compare.h"
#include "io/config.h"

namespace hvio::app {

void addCompareCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "compare",
      "run every config on every dataset, evaluate, write compare.md / compare.csv "
      "with the change against the first config");
  auto options = std::make_shared<eval::CompareOptions>();
  cmd->add_option("--dataset", options->datasets, "ASL dataset folder (repeatable)")->required();
  cmd->add_option("--config", options->configs,
                  "config file (repeatable; the first is the "
                  "reference of the relative change)")
      ->required();
  cmd->add_option("--out", options->out_dir, "output folder")->required();
  cmd->add_option("--set", options->overrides, "key=value override for every run (repeatable)");
  cmd->add_option("--sweep", options->sweeps,
                  "KEY=V1,V2,...: a run of every config per value (repeatable: per combination)");
  options->check_config = [](const std::string& config_file,
                             const std::vector<std::string>& overrides) {
    // As `hvio run` loads a config (estimator/run.cpp): every key known, every value well typed.
    const Config config = Config::fromFile(config_file, overrides);
    estimator::loadEstimatorParams(config);
    config.checkAllKeysUsed();
  };
  options->jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  cmd->add_option("--jobs", options->jobs,
                  "runs at once, each its own `hvio run` process (default: the number of cores)")
      ->default_val(options->jobs);
  cmd->add_option("--runner", options->executable,
                  "executable that provides `run` (default: this hvio)")
      ->group("");  // for tests and for comparing against another build
  addEvalFlags(cmd, &options->eval);
  cmd->callback([options] {
    const eval::CompareResult result = eval::runComparison(*options);
    std::ifstream table(result.compare_md);
    std::cout << table.rdbuf() << "\ncompare: " << result.compare_md << "\n         "
              << result.compare_csv << '\n';
    for (const std::string& png : result.plots.pngs) std::cout << "plot: " << png << '\n';
    if (result.failed > 0) {
      throw std::runtime_error(std::to_string(result.failed) + " of " +
                               std::to_string(result.rows.size()) +
                               " runs failed (their rows say why)");
    }
  });
}

}  // namespace hvio::app
