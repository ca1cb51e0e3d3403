// Writes RUN_DIR (DESIGN §6): trajectory.csv, trajectory.tum, features.csv and run.json,
// through a StagedDirectory: a failed run never leaves a half-written or mixed RUN_DIR, and only
// an empty folder or a previous run (marker .hvio-run) is ever replaced.
#pragma once

#include <string>
#include <vector>

#include "estimator/run_record.h"
#include "io/config.h"

namespace hvio::estimator {

// What run.json says about the run besides the record.
struct RunInfo {
  std::string dataset;
  std::string config_file;
  std::vector<std::string> overrides;
  double wall_s = 0.0;  // processing time of the whole run
};

// Sensor time covered by the record divided by the processing time: > 1 is faster than real
// time; 0 when wall_s is not positive.
double realTimeFactor(const RunRecord& record, double wall_s);

// Throws InputError if out_dir exists and is neither empty nor a previous run: a run never
// deletes anything else.
void checkRunDirectory(const std::string& out_dir);

void writeFeaturesCsv(const std::string& path, const std::vector<FrameStatsRow>& rows);
void writeRunJson(const std::string& path, const RunRecord& record, const RunInfo& info,
                  const Config& config);

void writeRunDirectory(const std::string& out_dir, const RunRecord& record, const RunInfo& info,
                       const Config& config);

}  // namespace hvio::estimator
