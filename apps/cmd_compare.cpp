#include <algorithm>
#include <fstream>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <thread>

#include "apps/commands.h"
#include "apps/eval_flags.h"
#include "core/error.h"
#include "estimator/estimator_params.h"
#include "eval/compare.h"
#include "io/config.h"

namespace hvio::app {
namespace {

// Prints the tables and where they are; a comparison with failed runs is an error exit.
void report(const eval::CompareResult& result) {
  std::ifstream table(result.compare_md);
  std::cout << table.rdbuf() << "\ncompare: " << result.compare_md << "\n         "
            << result.compare_csv << "\n         " << result.compare_tex << '\n';
  if (!result.report_html.empty()) std::cout << "report: " << result.report_html << '\n';
  for (const std::string& file : result.plots.files) std::cout << "plot: " << file << '\n';
  if (result.failed > 0) {
    throw std::runtime_error(std::to_string(result.failed) + " of " +
                             std::to_string(result.rows.size()) +
                             " runs failed or are missing (their rows say why)");
  }
}

void run(const eval::CompareOptions& options) {
  const eval::CompareResult result = eval::runComparison(options);
  if (!options.plan_only) {
    report(result);
    return;
  }
  std::cout << "plan: " << result.plan_json << "\njobs: " << result.jobs_txt << " ("
            << result.planned << " runs, a shell command each; then hvio compare --collect "
            << options.out_dir << ")\n";
}

}  // namespace

void addCompareCommand(CLI::App& app, const std::vector<std::string>& argv) {
  CLI::App* cmd = app.add_subcommand(
      "compare",
      "run every config on every dataset, evaluate, write compare.md / .csv / .tex, report.html "
      "with the change against the first config");
  auto options = std::make_shared<eval::CompareOptions>();
  options->command_line = argv;
  cmd->add_option("--dataset", options->datasets, "ASL dataset folder (repeatable)");
  cmd->add_option("--config", options->configs,
                  "config file (repeatable; the first is the "
                  "reference of the relative change)");
  cmd->add_option("--out", options->out_dir, "output folder");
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
  cmd->add_option("--caption", options->tex.caption, "compare.tex's caption (LaTeX)");
  cmd->add_option("--label", options->tex.label, "compare.tex's label")
      ->default_val(options->tex.label);
  cmd->add_flag("--plan-only", options->plan_only,
                "write OUT/plan.json and OUT/jobs.txt (a shell command per run) and run nothing");
  auto collect = std::make_shared<eval::CollectOptions>();
  cmd->add_option("--collect", collect->out_dir,
                  "tabulate the runs of the compare output DIR, whoever ran them; lists the "
                  "missing and failed ones")
      ->type_name("DIR");
  cmd->add_flag("--resume", collect->resume,
                "with --collect: first run again the runs that are missing or failed");
  cmd->callback([cmd, options, collect, argv] {
    if (collect->out_dir.empty()) {
      if (collect->resume) throw InputError("--resume", 0, "--resume", "needs --collect DIR");
      run(*options);
      return;
    }
    // The plan holds every setting of the runs: only how to run them may be given again.
    for (const char* planned :
         {"--dataset", "--config", "--out", "--set", "--sweep", "--plan-only", "--runner",
          "--frame", "--align", "--max-gap", "--no-plots", "--plot-format", "--no-report"}) {
      if (cmd->count(planned) > 0) {
        throw InputError(planned, 0, planned,
                         "not with --collect: the runs' settings are those of its plan.json");
      }
    }
    collect->jobs = options->jobs;
    collect->tex = options->tex;
    collect->command_line = argv;
    collect->plot = options->eval.plot;
    report(eval::collectComparison(*collect));
  });
}

}  // namespace hvio::app
