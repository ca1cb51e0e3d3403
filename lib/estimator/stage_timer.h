// Wall-clock time per pipeline stage, accumulated in milliseconds (run.json "timing_ms").
#pragma once

#include <chrono>
#include <map>
#include <string>

namespace hvio::estimator {

class ScopedStageTimer {
 public:
  ScopedStageTimer(std::map<std::string, double>* totals_ms, const char* stage)
      : totals_ms_(totals_ms), stage_(stage), start_(std::chrono::steady_clock::now()) {}
  ~ScopedStageTimer() {
    const std::chrono::duration<double, std::milli> elapsed =
        std::chrono::steady_clock::now() - start_;
    (*totals_ms_)[stage_] += elapsed.count();
  }
  ScopedStageTimer(const ScopedStageTimer&) = delete;
  ScopedStageTimer& operator=(const ScopedStageTimer&) = delete;

 private:
  std::map<std::string, double>* totals_ms_;
  const char* stage_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace hvio::estimator
