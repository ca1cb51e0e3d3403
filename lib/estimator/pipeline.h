// The estimator pipeline: consumes the measurements of a DataSource in time order and fills a
// RunRecord. Now: front end on every stereo frame and the IMU-only phase (static alignment,
// dead reckoning) for the state at every frame. Initialization and the sliding-window back end
// plug in here as further phases, fed by the same front-end output.
#pragma once

#include "core/calibration.h"
#include "estimator/estimator_params.h"
#include "estimator/imu_only_phase.h"
#include "estimator/run_record.h"
#include "frontend/feature_tracker.h"
#include "io/data_source.h"

namespace hvio::estimator {

class Pipeline {
 public:
  Pipeline(const EstimatorParams& params, const Calibration& calibration);

  void process(const Measurement& measurement);
  // End of data: completes every pending state and the phase list.
  void finish();

  const RunRecord& record() const { return record_; }
  RunRecord& record() { return record_; }

 private:
  void onImu(const ImuSample& sample);
  void onFrame(const StereoFrame& frame);
  void collectStates();

  EstimatorParams params_;
  frontend::FeatureTracker tracker_;
  ImuOnlyPhase imu_only_;
  int64_t max_feature_id_ = -1;
  RunRecord record_;
};

}  // namespace hvio::estimator
