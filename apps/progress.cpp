#include "apps/progress.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>

namespace hvio::app {

Progress::Progress(std::string label, std::string unit)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      enabled_(isatty(STDERR_FILENO) && std::getenv("CI") == nullptr),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

Progress::~Progress() {
  if (drawn_) std::fputc('\n', stderr);
}

void Progress::update(size_t done, size_t total) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (done < total && now - last_draw_ < std::chrono::milliseconds(200)) return;
  last_draw_ = now;
  const double elapsed_s = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed_s > 0.0 ? static_cast<double>(done) / elapsed_s : 0.0;
  const double eta_s = rate > 0.0 ? static_cast<double>(total - done) / rate : 0.0;
  std::fprintf(stderr, "\r%s %zu/%zu %s  %.1f/s  ETA %.0f s   ", label_.c_str(), done, total,
               unit_.c_str(), rate, eta_s);
  drawn_ = done < total;
  // Finished: end the line so that the next log line starts on its own.
  if (!drawn_) std::fputc('\n', stderr);
  std::fflush(stderr);
}

std::function<void(size_t, size_t)> Progress::callback() {
  return [this](size_t done, size_t total) { update(done, total); };
}

}  // namespace hvio::app
