// `hvio compare`: every config on every dataset, each run evaluated, one table with the
// relative change of each config against the first (paper IV.A: "reduces the RMSE by 38.4 %").
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "eval/evaluate.h"

namespace hvio::eval {

struct CompareRow {
  std::string dataset;  // short name (folder name)
  std::string config;   // short name (file stem)
  std::string run_dir;
  std::string eval_dir;            // where metrics.json / errors.csv are, empty if failed
  std::optional<Metrics> metrics;  // null: the run or its evaluation failed
  std::string failure;             // why it failed
};

// The numbers of one row that compare reports, in table order.
struct CompareValues {
  std::optional<double> init_rmse_x_m;
  std::optional<double> init_rmse_y_m;
  std::optional<double> init_rmse_z_m;
  std::optional<double> ate_rmse_m;
  std::optional<double> drift_percent;
  std::optional<double> max_abs_error_m;  // largest of x, y, z
};
CompareValues compareValues(const std::optional<Metrics>& metrics);

// 100 (value - base) / base: negative is a reduction. Null if either is null or base is 0.
std::optional<double> relativeChangePercent(const std::optional<double>& base,
                                            const std::optional<double>& value);

// compare.tex's caption and label (LaTeX, written as given).
struct TexOptions {
  std::string caption =
      "Init-window RMSE, long-term ATE and drift per dataset and config, and the change against "
      "the first config.";
  std::string label = "tab:compare";
};

// Writes out_dir/compare.md, compare.csv and compare.tex (each atomically). Rows are grouped by
// dataset; each row's change is against the row of the same dataset whose config is rows' first
// config.
void writeComparison(const std::vector<CompareRow>& rows, const std::string& out_dir,
                     const TexOptions& tex = {});

struct CompareOptions {
  std::vector<std::string> datasets;
  std::vector<std::string> configs;
  std::vector<std::string> overrides;  // --set key=value, passed to every run
  std::vector<std::string> sweeps;     // --sweep KEY=V1,V2,... (eval/sweep.h)
  // Loads config_file with overrides as `hvio run` would and throws InputError if that run would
  // refuse it. Called for every config (with --set) and every swept value before the first run;
  // unset, the runs find bad configs themselves. (The estimator's params are not eval's to load.)
  std::function<void(const std::string& config_file, const std::vector<std::string>& overrides)>
      check_config;
  std::string out_dir;
  std::string executable = "/proc/self/exe";  // the hvio binary that provides `run`
  int jobs = 1;      // runs at once, each its own child process (with its evaluation); at least 1
  EvalOptions eval;  // frame, align, params, plots; its dataset/run/out fields are set per run
  bool plan_only = false;  // write OUT/plan.json and OUT/jobs.txt, run nothing
  TexOptions tex;
  std::vector<std::string> command_line;  // the command that asked for it, for report.html
};

struct CompareResult {
  std::vector<CompareRow> rows;  // empty for --plan-only
  size_t failed = 0;
  size_t planned = 0;  // runs in the plan, for --plan-only
  std::string compare_md;
  std::string compare_csv;
  std::string compare_tex;
  std::string report_html;  // empty without
  std::string plan_json;
  std::string jobs_txt;
  PlotResult plots;
};

// Plans a run of every config on every dataset, and with sweeps of every combination of swept
// values (config `<config>@K=V`, its values passed as more --set), and writes the plan as
// OUT/plan.json and OUT/jobs.txt (eval/compare_plan.h). Then, unless plan_only, runs
// `<executable> [-q|-v] run --dataset D --config C --out OUT/runs/<dataset>__<config> [--set ...]`
// for each (-q or -v after the log level), options.jobs at a time, evaluates each successful run
// into its run folder's eval/ and writes the comparison. The rows are in (dataset, config, sweep)
// order whatever order the runs finish in. A failed run (non-zero exit, or an evaluation error)
// is a row marked failed; the others are still written. Throws InputError, before any run, only
// for bad options (no dataset, no config, jobs < 1, a bad sweep, a config that check_config
// refuses).
CompareResult runComparison(const CompareOptions& options);

struct CollectOptions {
  std::string out_dir;  // a compare output: holds plan.json
  bool resume = false;  // first run again every run that has no evaluation
  int jobs = 1;         // runs at once for resume
  PlotOptions plot;     // the interpreter and script; the formats are the plan's
  TexOptions tex;
  std::vector<std::string> command_line;  // for report.html
};

// `hvio compare --collect OUT [--resume]`: the tables (and plots, if planned) of whatever runs
// of OUT's plan are there, by whichever engine ran them; the missing and failed ones are rows
// that say why. With resume, first runs those again as runComparison does. Throws InputError for
// a folder that is not a compare output or a bad plan.json.
CompareResult collectComparison(const CollectOptions& options);

}  // namespace hvio::eval
