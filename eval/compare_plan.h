// The plan of `hvio compare`: every (dataset, config, swept value) run, the self-contained shell
// command that makes and evaluates it, and how its outcome is read back from its folder. The plan
// is written as OUT/plan.json and OUT/jobs.txt before any run starts, so that any engine can run
// the middle (this process with --jobs, a Slurm job array, GNU parallel) and `--collect` can
// tabulate whatever is there afterwards, the same way whichever engine ran it.
#pragma once

#include <string>
#include <vector>

#include "eval/compare.h"
#include "eval/evaluate.h"

namespace hvio::eval {

struct PlannedRun {
  std::string dataset;                 // short name (folder name)
  std::string config;                  // short name (file stem), `@K=V` for a sweep point
  std::string dataset_dir;             // absolute
  std::string config_file;             // absolute
  std::vector<std::string> overrides;  // the run's --set, the comparison's then the sweep's
  std::string run_dir;                 // absolute: OUT/runs/<dataset>__<config>
};

struct ComparePlan {
  std::string out_dir;     // absolute
  std::string executable;  // absolute path of the hvio that runs and evaluates
  std::string log_flag;    // "-q", "-v" or empty: the runs log as much as the comparison
  EvalOptions eval;        // its frame, align, params.max_gap_s and plots are planned
  std::vector<PlannedRun> runs;
};

// `hvio [-q|-v] run --dataset D --config C --out RUN_DIR [--set ...] --error-file RUN_DIR.error`
// (argv, no shell).
std::vector<std::string> runArgv(const ComparePlan& plan, const PlannedRun& run);
// `hvio [-q|-v] eval --dataset D --run RUN_DIR ...` with the plan's evaluation settings (argv).
std::vector<std::string> evalArgv(const ComparePlan& plan, const PlannedRun& run);

// The jobs.txt line of one run, for /bin/sh: removes what an earlier try left, records the start,
// runs `hvio run`, then `hvio eval` into RUN_DIR/eval, and removes the record. A step that fails
// records why ("hvio run exited with N") and its exit status is the line's; a line killed with
// its shell leaves the start record.
std::string jobCommand(const ComparePlan& plan, const PlannedRun& run);

// Writes OUT/plan.json and OUT/jobs.txt (one line per run, in plan order), each atomically.
void writePlan(const ComparePlan& plan);

// Reads OUT/plan.json. InputError naming the file and field if it is missing, is not a compare
// plan, or lacks a field.
ComparePlan readPlan(const std::string& out_dir);

// Removes a run's output, its staging folders, its failure record and error message, before it
// is run again.
void clearRun(const PlannedRun& run);

// The record of a run's outcome, RUN_DIR.failed (one line), as the jobs.txt line keeps it: set
// to "started and did not finish (killed?)" when the run starts, replaced by why it failed, or
// removed when it succeeds.
void recordStart(const PlannedRun& run);
void recordFailure(const PlannedRun& run, const std::string& why);
void recordSuccess(const PlannedRun& run);

// The row of a planned run from what is on disk: its metrics from RUN_DIR/eval/metrics.json,
// else why there are none: the record (an exit status above 128 named as the signal that killed
// the step) with the run's own error message when it left one, a run that was not evaluated, or
// a run that never started.
CompareRow collectRow(const PlannedRun& run);

}  // namespace hvio::eval
