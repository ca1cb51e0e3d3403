#include <fstream>
#include <iostream>
#include <memory>

#include "apps/commands.h"
#include "apps/eval_flags.h"
#include "eval/evaluate.h"

namespace hvio::app {

void addEvalCommand(CLI::App& app, const std::vector<std::string>& argv) {
  CLI::App* cmd = app.add_subcommand(
      "eval",
      "score a run (or a trajectory file) against RTK / ground truth: metrics.json, "
      "errors.csv, table.md, plots, report.html");
  auto options = std::make_shared<eval::EvalOptions>();
  options->command_line = argv;
  auto init_window = std::make_shared<std::string>();
  auto* dataset = cmd->add_option("--dataset", options->dataset_dir, "ASL dataset folder");
  auto* run = cmd->add_option("--run", options->run_dir,
                              "run folder of `hvio run` (or any "
                              "folder with trajectory.csv/.tum)");
  auto* reference = cmd->add_option("--reference", options->reference_file,
                                    "reference trajectory file (TUM or EuRoC/ASL csv)");
  auto* estimate = cmd->add_option("--estimate", options->estimate_file,
                                   "estimated trajectory file (TUM or EuRoC/ASL csv)");
  dataset->excludes(reference)->excludes(estimate);
  run->excludes(reference)->excludes(estimate);
  cmd->add_option("--out", options->out_dir, "output folder (default RUN/eval)");
  cmd->add_option("--init-window", *init_window,
                  "T0:T1 seconds from the start; overrides run.json's init window");
  cmd->add_option("--rpe-segments", options->params.rpe_segments_m,
                  "RPE segment lengths in m, comma separated (default 10..50 % of the distance)")
      ->delimiter(',')
      ->check(CLI::PositiveNumber);
  addEvalFlags(cmd, options.get());
  cmd->callback([options, init_window] {
    if (!init_window->empty()) {
      options->init_window = eval::parseTimeWindow(*init_window, "--init-window");
    }
    const eval::EvalResult result = eval::evaluateRun(*options);
    std::ifstream table(result.table_md);
    std::cout << table.rdbuf() << "\nmetrics: " << result.metrics_json
              << "\nerrors: " << result.errors_csv << '\n';
    if (!result.report_html.empty()) std::cout << "report: " << result.report_html << '\n';
    for (const std::string& file : result.plots.files) std::cout << "plot: " << file << '\n';
  });
}

}  // namespace hvio::app
