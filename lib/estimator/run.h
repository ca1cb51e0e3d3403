// `hvio run` as a library call: config + dataset in, RUN_DIR out.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace hvio::estimator {

struct RunOptions {
  std::string dataset_dir;
  std::string config_file;
  std::vector<std::string> overrides;  // "key=value", applied after the config file
  std::string out_dir;
};

struct RunSummary {
  size_t frames = 0;
  size_t trajectory_rows = 0;
  double wall_s = 0.0;
  double real_time_factor = 0.0;
};

// Called after every stereo frame with the frames done and the frames the dataset lists.
using ProgressFn = std::function<void(size_t frames_done, size_t frames_total)>;

// Loads and checks the config (every key must be known), opens the dataset, streams it through
// the pipeline and writes RUN_DIR. Bad input throws InputError before anything is written.
RunSummary runEstimator(const RunOptions& options, const ProgressFn& progress = {});

}  // namespace hvio::estimator
