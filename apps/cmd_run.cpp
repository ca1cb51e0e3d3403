// hvio run --dataset DIR --config configs/<x>.yaml --out RUN_DIR [--set key=value ...]
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>

#include "apps/commands.h"
#include "estimator/run.h"

namespace hvio::app {

namespace {

// Frames done / total, rate and ETA on one rewritten stderr line; only on a terminal.
class TerminalProgress {
 public:
  void operator()(size_t done, size_t total) {
    const double elapsed_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double rate = elapsed_s > 0.0 ? static_cast<double>(done) / elapsed_s : 0.0;
    const double eta_s = rate > 0.0 ? static_cast<double>(total - std::min(done, total)) / rate : 0;
    std::fprintf(stderr, "\rframes %zu/%zu  %.1f fps  ETA %.0f s ", done, total, rate, eta_s);
    if (done >= total) std::fprintf(stderr, "\n");
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace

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
    estimator::ProgressFn progress;
    if (isatty(fileno(stderr))) progress = TerminalProgress();
    const estimator::RunSummary summary = estimator::runEstimator(*options, progress);
    std::cout << options->out_dir << ": " << summary.trajectory_rows << " states, "
              << summary.frames << " frames in " << summary.wall_s << " s (real-time factor "
              << summary.real_time_factor << ")\n";
  });
}

}  // namespace hvio::app
