#include "estimator/pipeline.h"

#include <algorithm>
#include <variant>

#include "estimator/stage_timer.h"

namespace hvio::estimator {

Pipeline::Pipeline(const EstimatorParams& params, const Calibration& calibration)
    : params_(params), tracker_(params.frontend, calibration), imu_only_(params.imu) {}

void Pipeline::process(const Measurement& measurement) {
  const int64_t t_ns = measurementTime(measurement);
  if (!record_.t_first_ns) record_.t_first_ns = t_ns;
  record_.t_last_ns = t_ns;
  if (const auto* imu = std::get_if<ImuSample>(&measurement)) {
    onImu(*imu);
  } else if (const auto* frame = std::get_if<StereoFrame>(&measurement)) {
    onFrame(*frame);
  } else {
    ++record_.counts.rtk_samples;  // RTK is for evaluation only; the estimator never uses it
  }
}

void Pipeline::onImu(const ImuSample& sample) {
  ScopedStageTimer timer(&record_.timing_ms, "imu");
  ++record_.counts.imu_samples;
  imu_only_.addImu(sample);
  collectStates();
}

void Pipeline::onFrame(const StereoFrame& frame) {
  ++record_.counts.stereo_frames;
  {
    ScopedStageTimer timer(&record_.timing_ms, "frontend");
    const frontend::FrameFeatures features = tracker_.process(frame);
    record_.frame_stats.push_back({frame.t_ns, features.stats});
    if (features.stats.keyframe) ++record_.counts.keyframes;
    for (const frontend::FeatureObservation& f : features.features) {
      max_feature_id_ = std::max(max_feature_id_, f.id);
    }
  }
  ScopedStageTimer timer(&record_.timing_ms, "imu");
  imu_only_.requestState(frame.t_ns);
  collectStates();
}

void Pipeline::collectStates() {
  for (const NavState& s : imu_only_.takeStates()) record_.trajectory.push_back(s);
}

void Pipeline::finish() {
  {
    ScopedStageTimer timer(&record_.timing_ms, "imu");
    record_.counts.frames_without_later_imu = imu_only_.finish();
    collectStates();
  }
  record_.counts.features_detected = static_cast<size_t>(max_feature_id_ + 1);
  record_.alignment = imu_only_.alignment();
  record_.phases.clear();
  if (record_.t_first_ns) {
    record_.phases.push_back({"imu_only", *record_.t_first_ns, *record_.t_last_ns});
  }
}

}  // namespace hvio::estimator
