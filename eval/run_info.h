// The parts of a run's run.json (written by `hvio run`, contract in the common brief) that the
// evaluator reads. Every field is optional so that partial or older files still evaluate.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace hvio::eval {

struct RunInfo {
  std::string path;
  std::optional<std::string> init_method;
  std::optional<bool> init_success;
  std::optional<int64_t> init_t_ns;
  std::optional<int64_t> window_t_start_ns;
  std::optional<int64_t> window_t_end_ns;
  std::vector<double> homography_indicator;  // paper eq. 21 per feature
  std::optional<double> real_time_factor;
};

// Throws InputError naming the file and the field for unreadable JSON or mistyped fields.
RunInfo readRunJson(const std::string& path);

}  // namespace hvio::eval
