// Progress for long commands: "label 120/600 frames  35.2/s  ETA 14 s" redrawn on one stderr
// line, only when stderr is a terminal and CI is unset, so CI logs stay quiet.
#pragma once

#include <chrono>
#include <cstddef>
#include <functional>
#include <string>

namespace hvio::app {

class Progress {
 public:
  Progress(std::string label, std::string unit);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void update(size_t done, size_t total);
  // The callback form library functions take.
  std::function<void(size_t, size_t)> callback();

 private:
  std::string label_;
  std::string unit_;
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace hvio::app
