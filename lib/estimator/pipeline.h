// The estimator pipeline (paper Fig. 2): consumes the measurements of a DataSource in time order
// and fills a RunRecord. Every stereo frame goes through the front end; its state comes from
//   1. the IMU-only phase (static alignment, dead reckoning) until the body has climbed
//      estimator.init.start_height_m with enough features tracked (paper III.C);
//   2. then the next window_size keyframes are collected and handed to the initializer
//      (homography, paper III.B-E, or the PnP baseline); their states are replaced by the
//      initializer's; on failure the oldest keyframe is dropped and the next one retried;
//   3. then the sliding-window back end (paper III.F) gives the state of every later frame;
//   4. if a back-end step fails (failure_detection.h), the back end is dropped and the pipeline
//      returns to 2., the frames' states dead-reckoned with the IMU from the last good state, the
//      window starting at the first frame with init.min_features features and initialized with
//      failure.reinit_method (default PnP: the homography cannot re-initialize in a hover).
// A frame is processed once the IMU has reached its time, so that its IMU-only state and the
// pre-integration up to it exist.
#pragma once

#include <deque>
#include <memory>
#include <optional>
#include <vector>

#include "backend/sliding_window.h"
#include "core/calibration.h"
#include "estimator/estimator_params.h"
#include "estimator/failure_detection.h"
#include "estimator/frontend_thread.h"
#include "estimator/imu_only_phase.h"
#include "estimator/run_record.h"
#include "estimator/zero_velocity.h"
#include "frontend/feature_tracker.h"
#include "imu/imu_buffer.h"
#include "init/init_params.h"
#include "init/window_frame.h"
#include "io/data_source.h"

namespace hvio::estimator {

class Pipeline {
 public:
  Pipeline(const EstimatorParams& params, const Calibration& calibration);

  // A measurement of the dataset; stereo frames go through the pipeline's own front end.
  void process(const Measurement& measurement);
  // A measurement whose frame was tracked elsewhere (FrontendThread); do not mix with the above
  // in one run: a tracker must see every frame.
  void process(TrackedMeasurement measurement);
  // End of data: completes every pending state and the phase list.
  void finish();

  const RunRecord& record() const { return record_; }
  RunRecord& record() { return record_; }

 private:
  enum class Stage { kImuOnly, kInitializing, kVio };

  struct PendingFrame {
    frontend::FrameFeatures features;
    size_t stats_row = 0;  // index in record_.frame_stats
  };

  void onImu(const ImuSample& sample);
  void onFrame(frontend::FrameFeatures features);
  // Pairs the IMU-only states that became ready with their pending frames.
  void processReadyFrames();
  void processFrame(PendingFrame frame, const NavState& imu_only_state);
  // Drops the back end after a failed step at t_ns and returns to initializing.
  void recoverFromFailure(int64_t t_ns, const std::vector<FailureReason>& reasons);
  // The last trajectory row propagated to t_ns with the IMU (after a failure).
  NavState deadReckon(int64_t t_ns) const;
  bool climbedToStart(const NavState& state, const frontend::FrameFeatures& features) const;
  void addToInitWindow(const frontend::FrameFeatures& features, const NavState& state,
                       const std::optional<init::Stillness>& still);
  void tryInitialize();
  // Replaces the trajectory rows of the window (and of the frames between its keyframes) by the
  // initialized states.
  void applyInitialization(const std::vector<NavState>& states);
  void startPhase(const char* name, int64_t t_ns);

  EstimatorParams params_;
  // params_.init with failure.reinit_method: the initializer's settings after a reset.
  init::InitParams reinit_params_;
  Calibration calibration_;
  Vec3 g_w_;
  std::unique_ptr<frontend::FeatureTracker> tracker_;  // made on the first untracked frame
  ImuOnlyPhase imu_only_;
  ZeroVelocityDetector zero_velocity_;
  imu::ImuBuffer imu_buffer_;
  std::deque<PendingFrame> pending_;
  std::optional<int64_t> previous_frame_t_ns_;
  Stage stage_ = Stage::kImuOnly;
  std::vector<init::WindowFrame> init_window_;
  std::unique_ptr<backend::SlidingWindow> backend_;
  FailureDetector failure_detector_;
  // After a failure until the re-initialization: states by deadReckon(), not the IMU-only phase
  // (whose dead reckoning from the start has drifted).
  bool recovering_ = false;
  int frames_since_window_frame_ = 0;     // frames not added since the init window's newest
  bool still_since_window_frame_ = true;  // ... and whether all of them were still
  int64_t max_feature_id_ = -1;
  RunRecord record_;
};

}  // namespace hvio::estimator
