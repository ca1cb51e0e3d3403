// hvio run --dataset DIR --config configs/<x>.yaml --out RUN_DIR [--set key=value ...]
#include <algorithm>
#include <exception>
#include <iostream>
#include <memory>
#include <string>

#include "apps/commands.h"
#include "apps/progress.h"
#include "estimator/run.h"
#include "io/atomic_file.h"

namespace hvio::app {

void addRunCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("run", "run the estimator on an ASL dataset, write RUN_DIR");
  auto options = std::make_shared<estimator::RunOptions>();
  cmd->add_option("--dataset", options->dataset_dir, "ASL dataset folder (DIR or DIR/mav0)")
      ->required();
  cmd->add_option("--config", options->config_file, "estimator config, e.g. configs/paper.yaml")
      ->required();
  cmd->add_option("--out", options->out_dir, "output folder RUN_DIR")->required();
  cmd->add_option("--set", options->overrides, "override one config key: key=value");
  auto error_file = std::make_shared<std::string>();
  cmd->add_option("--error-file", *error_file,
                  "on failure, also write the error message (one line) to this file")
      ->group("");  // for hvio compare, which shows it in the failed run's row
  cmd->callback([options, error_file] {
    Progress progress("run", "frames");
    estimator::RunSummary summary;
    try {
      summary = estimator::runEstimator(*options, progress.callback());
    } catch (const std::exception& e) {
      if (!error_file->empty()) {
        std::string line = e.what();
        std::replace(line.begin(), line.end(), '\n', ' ');
        writeFileAtomically(*error_file, [&](std::ostream& out) { out << line << '\n'; });
      }
      throw;
    }
    std::cout << options->out_dir << ": " << summary.trajectory_rows << " states, "
              << summary.frames << " frames in " << summary.wall_s << " s (real-time factor "
              << summary.real_time_factor << ")\n";
  });
}

}  // namespace hvio::app
