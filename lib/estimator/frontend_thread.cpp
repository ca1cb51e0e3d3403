#include "estimator/frontend_thread.h"

#include <algorithm>
#include <utility>

#include "estimator/stage_timer.h"

namespace hvio::estimator {

FrontendThread::FrontendThread(DataSource* source, const frontend::FrontendParams& params,
                               const Calibration& calibration, FrameCheck check, size_t capacity)
    : source_(source),
      tracker_(params, calibration),
      check_(std::move(check)),
      capacity_(std::max<size_t>(capacity, 1)) {
  worker_ = std::thread([this] { run(); });
}

FrontendThread::~FrontendThread() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  if (worker_.joinable()) worker_.join();
}

void FrontendThread::run() {
  try {
    while (true) {
      std::optional<Measurement> m;
      {
        ScopedStageTimer timer(&timing_ms_, "read");
        m = source_->next();
      }
      if (!m) break;
      std::optional<TrackedMeasurement> tracked;
      if (const auto* frame = std::get_if<StereoFrame>(&*m)) {
        if (check_) check_(*frame);
        ScopedStageTimer timer(&timing_ms_, "frontend");
        tracked = tracker_.process(*frame);
      } else if (const auto* imu = std::get_if<ImuSample>(&*m)) {
        tracked = *imu;
      } else {
        tracked = std::get<RtkSample>(*m);
      }
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock, [this] { return stop_ || queue_.size() < capacity_; });
      if (stop_) return;
      queue_.push_back(std::move(*tracked));
      lock.unlock();
      changed_.notify_all();
    }
  } catch (...) {
    std::lock_guard<std::mutex> lock(mutex_);
    error_ = std::current_exception();
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    done_ = true;
  }
  changed_.notify_all();
}

std::optional<TrackedMeasurement> FrontendThread::next() {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return done_ || !queue_.empty(); });
  if (!queue_.empty()) {
    TrackedMeasurement m = std::move(queue_.front());
    queue_.pop_front();
    lock.unlock();
    changed_.notify_all();
    return m;
  }
  lock.unlock();
  if (worker_.joinable()) worker_.join();  // it has returned: its timing is complete
  if (error_) std::rethrow_exception(error_);
  return std::nullopt;
}

}  // namespace hvio::estimator
