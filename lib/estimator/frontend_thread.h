// The front end in its own thread, a bounded number of measurements ahead of the estimator
// (VINS-Fusion's feature tracker thread): reading and decoding the dataset and tracking the
// features of frame k overlap the back end's solve of frame k - 1. The tracker sees the same
// frames in the same order as it would inline, so the features, and hence every state, are
// identical to a single-threaded run.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <variant>

#include "frontend/feature_tracker.h"
#include "io/data_source.h"

namespace hvio::estimator {

// A measurement after the front end: a stereo frame is replaced by its tracked features.
using TrackedMeasurement = std::variant<ImuSample, frontend::FrameFeatures, RtkSample>;

class FrontendThread {
 public:
  // Called in the worker on every stereo frame before it is tracked; may throw (bad input).
  using FrameCheck = std::function<void(const StereoFrame&)>;

  // source must outlive this object and is used only by the worker until next() has returned
  // nullopt (or this object is destroyed). capacity: measurements queued ahead at most.
  FrontendThread(DataSource* source, const frontend::FrontendParams& params,
                 const Calibration& calibration, FrameCheck check, size_t capacity = 1024);
  // Stops the worker (it finishes the measurement it is reading) and joins it.
  ~FrontendThread();
  FrontendThread(const FrontendThread&) = delete;
  FrontendThread& operator=(const FrontendThread&) = delete;

  // The next measurement in the source's order, nullopt at the end. An exception thrown by the
  // source, the check or the tracker is rethrown here, after the measurements before it.
  std::optional<TrackedMeasurement> next();
  // Time of the worker's stages ("read", "frontend") in ms; complete once next() returned nullopt.
  const std::map<std::string, double>& timingMs() const { return timing_ms_; }

 private:
  void run();

  DataSource* source_;
  frontend::FeatureTracker tracker_;
  FrameCheck check_;
  size_t capacity_;
  std::map<std::string, double> timing_ms_;  // written by the worker only until it ends

  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<TrackedMeasurement> queue_;
  bool done_ = false;  // the worker has pushed its last measurement
  bool stop_ = false;  // the consumer is gone
  std::exception_ptr error_;
  std::thread worker_;
};

}  // namespace hvio::estimator
