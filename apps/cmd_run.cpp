// hvio run --dataset DIR --config configs/<x>.yaml --out RUN_DIR [--set key=value ...]
#include <iostream>
#include <memory>

#include "apps/commands.h"
#include "apps/progress.h"
#include "estimator/run.h"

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
  cmd->callback([options] {
    Progress progress("run", "frames");
    const estimator::RunSummary summary = estimator::runEstimator(*options, progress.callback());
    std::cout << options->out_dir << ": " << summary.trajectory_rows << " states, "
              << summary.frames << " frames in " << summary.wall_s << " s (real-time factor "
              << summary.real_time_factor << ")\n";
  });
}

}  // namespace hvio::app
