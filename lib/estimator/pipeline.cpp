#include "estimator/pipeline.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <variant>

#include <spdlog/spdlog.h>

#include "core/time.h"
#include "estimator/stage_timer.h"
#include "init/initializer.h"

namespace hvio::estimator {

namespace {

imu::ImuBias biasOf(const NavState& state) {
  return {state.bias_gyro_radps, state.bias_accel_mps2};
}

const char* windowFillName(init::WindowFill fill) {
  return fill == init::WindowFill::kEveryFrame ? "every_frame" : "keyframes";
}

// estimator.init with the method of a re-initialization (failure.reinit_method).
init::InitParams reinitParams(const EstimatorParams& params) {
  init::InitParams p = params.init;
  p.method = params.failure.reinit_method.value_or(params.init.method);
  return p;
}

}  // namespace

Pipeline::Pipeline(const EstimatorParams& params, const Calibration& calibration)
    : params_(params),
      reinit_params_(reinitParams(params)),
      calibration_(calibration),
      g_w_(0, 0, -params.imu.gravity_mps2),
      imu_only_(params.imu),
      zero_velocity_(params.zero_velocity, params.imu),
      failure_detector_(params.failure) {
  record_.init.method = init::initMethodName(params.init.method);
  record_.init.start_height_m = params.init.start_height_m;
  record_.init.window_fill = windowFillName(params.init.window_fill);
}

void Pipeline::process(const Measurement& measurement) {
  if (const auto* frame = std::get_if<StereoFrame>(&measurement)) {
    frontend::FrameFeatures features;
    {
      ScopedStageTimer timer(&record_.timing_ms, "frontend");
      if (!tracker_) {
        tracker_ = std::make_unique<frontend::FeatureTracker>(params_.frontend, calibration_);
      }
      features = tracker_->process(*frame);
    }
    process(TrackedMeasurement(std::move(features)));
  } else if (const auto* imu = std::get_if<ImuSample>(&measurement)) {
    process(TrackedMeasurement(*imu));
  } else {
    process(TrackedMeasurement(std::get<RtkSample>(measurement)));
  }
}

void Pipeline::process(TrackedMeasurement measurement) {
  const int64_t t_ns = std::visit([](const auto& m) { return m.t_ns; }, measurement);
  if (!record_.t_first_ns) {
    record_.t_first_ns = t_ns;
    record_.phases.push_back({"imu_only", t_ns, t_ns});
  }
  record_.t_last_ns = t_ns;
  if (const auto* imu = std::get_if<ImuSample>(&measurement)) {
    onImu(*imu);
  } else if (auto* features = std::get_if<frontend::FrameFeatures>(&measurement)) {
    onFrame(std::move(*features));
  } else {
    ++record_.counts.rtk_samples;  // RTK is for evaluation only; the estimator never uses it
  }
}

void Pipeline::onImu(const ImuSample& sample) {
  {
    ScopedStageTimer timer(&record_.timing_ms, "imu");
    ++record_.counts.imu_samples;
    imu_buffer_.add(sample);
    imu_only_.addImu(sample);
    zero_velocity_.addImu(sample);
  }
  processReadyFrames();
}

void Pipeline::onFrame(frontend::FrameFeatures features) {
  ++record_.counts.stereo_frames;
  const int64_t t_ns = features.t_ns;
  PendingFrame pending;
  pending.features = std::move(features);
  const frontend::FrameStats& stats = pending.features.stats;
  pending.stats_row = record_.frame_stats.size();
  record_.frame_stats.push_back({t_ns, stats, std::nullopt});
  if (stats.keyframe) ++record_.counts.keyframes;
  for (const frontend::FeatureObservation& f : pending.features.features) {
    max_feature_id_ = std::max(max_feature_id_, f.id);
  }
  pending_.push_back(std::move(pending));
  {
    ScopedStageTimer timer(&record_.timing_ms, "imu");
    imu_only_.requestState(t_ns);
  }
  processReadyFrames();
}

void Pipeline::processReadyFrames() {
  for (const NavState& state : imu_only_.takeStates()) {
    if (pending_.empty()) throw std::logic_error("Pipeline: an IMU-only state without its frame");
    PendingFrame frame = std::move(pending_.front());
    pending_.pop_front();
    const int64_t t_ns = frame.features.t_ns;
    processFrame(std::move(frame), state);
    previous_frame_t_ns_ = t_ns;
  }
}

void Pipeline::processFrame(PendingFrame frame, const NavState& imu_only_state) {
  const int64_t t_ns = frame.features.t_ns;
  if (!imu_buffer_.covers(t_ns, t_ns)) {
    // After the last IMU sample (end of data): nothing to integrate, hold the last state.
    NavState held = record_.trajectory.empty() ? imu_only_state : record_.trajectory.back();
    held.t_ns = t_ns;
    record_.trajectory.push_back(held);
    return;
  }
  const bool still = zero_velocity_.still(frame.features);
  std::optional<init::Stillness> stillness;
  if (still) {
    ++record_.counts.still_frames;
    record_.frame_stats[frame.stats_row].still = true;
    stillness =
        init::Stillness{params_.zero_velocity.sigma_mps, params_.zero_velocity.position_sigma_m};
  }
  if (stage_ == Stage::kVio) {
    NavState state;
    {
      ScopedStageTimer timer(&record_.timing_ms, "backend");
      state = backend_->addFrame(t_ns, frame.features, imu_buffer_, stillness);
    }
    const std::vector<FailureReason> reasons =
        params_.failure.enabled
            ? failure_detector_.check(record_.trajectory.back(), state, backend_->lastSolve())
            : std::vector<FailureReason>();
    if (reasons.empty()) {
      record_.trajectory.push_back(state);
      record_.frame_stats[frame.stats_row].solve = backend_->lastSolve();
      imu_buffer_.dropBefore(backend_->oldestTimeNs());
      return;
    }
    recoverFromFailure(t_ns, reasons);
  }
  NavState state = recovering_ ? deadReckon(t_ns) : imu_only_state;
  if (still && !record_.trajectory.empty()) {
    // Still: the position is held and the velocity is zero; the IMU-only phase goes on from here
    // (a later reset's dead reckoning starts from this row anyway).
    state.p_w_b = record_.trajectory.back().p_w_b;
    state.v_w_b.setZero();
    if (!recovering_) imu_only_.holdStill(state.p_w_b);
  }
  record_.trajectory.push_back(state);
  if (stage_ == Stage::kImuOnly && climbedToStart(imu_only_state, frame.features)) {
    stage_ = Stage::kInitializing;
    startPhase("initializing", t_ns);
    spdlog::info(
        "{}: initializing on the next {} {}",
        params_.init.start_height_m > 0.0
            ? fmt::format("climbed {:.2f} m", params_.init.start_height_m)
            : std::string("start"),
        params_.backend.window_size,
        params_.init.window_fill == init::WindowFill::kEveryFrame ? "frames" : "keyframes");
  }
  if (stage_ == Stage::kInitializing) {
    // The first window frame of the first initialization has the features by climbedToStart();
    // after a failure the window waits for them too (the images may still be useless). A
    // re-initialization also takes a frame after kReinitMaxSkippedFrames frames without a
    // keyframe: a hovering rig makes no parallax, so its window would never fill and it would
    // dead-reckon to the end, while the stereo PnP initializer needs no parallax (VINS-Fusion
    // fills its window with every frame). The first initialization starts in the climb, where
    // keyframes come every few frames.
    constexpr int kReinitMaxSkippedFrames = 3;
    const init::InitParams& init = recovering_ ? reinit_params_ : params_.init;
    const bool add =
        init_window_.empty()
            ? static_cast<int>(frame.features.features.size()) >= init.min_features
            : frame.features.stats.keyframe || init.window_fill == init::WindowFill::kEveryFrame ||
                  (recovering_ && frames_since_window_frame_ >= kReinitMaxSkippedFrames);
    if (add) {
      std::optional<init::Stillness> window_stillness = stillness;
      if (window_stillness) window_stillness->since_previous = still_since_window_frame_;
      addToInitWindow(frame.features, record_.trajectory.back(), window_stillness);
      frames_since_window_frame_ = 0;
      still_since_window_frame_ = true;
    } else {
      ++frames_since_window_frame_;
      still_since_window_frame_ = still_since_window_frame_ && still;
    }
    if (static_cast<int>(init_window_.size()) == params_.backend.window_size) tryInitialize();
  }
  imu_buffer_.dropBefore(init_window_.empty() ? t_ns : init_window_.front().t_ns);
}

bool Pipeline::climbedToStart(const NavState& state,
                              const frontend::FrameFeatures& features) const {
  const double height_m = state.p_w_b.z() - imu_only_.alignment()->state.p_w_b.z();
  return (params_.init.start_height_m <= 0.0 || height_m >= params_.init.start_height_m) &&
         static_cast<int>(features.features.size()) >= params_.init.min_features;
}

void Pipeline::addToInitWindow(const frontend::FrameFeatures& features, const NavState& state,
                               const std::optional<init::Stillness>& still) {
  init::WindowFrame frame;
  frame.t_ns = features.t_ns;
  frame.features = features;
  frame.state = state;
  frame.still = still;
  // The alignment's bias is known to its spread only at the first initialization from a start
  // at rest; after a reset the state's bias is the back end's last, of unknown deviation.
  const imu::StaticAlignment& alignment = *imu_only_.alignment();
  if (!recovering_ && alignment.at_rest) {
    frame.bias_gyro_sigma_radps =
        imu::gyroBiasSigmaRadps(alignment, calibration_.imu.gyro_random_walk, frame.t_ns);
    frame.velocity_sigma_mps = imu::deadReckoningVelocitySigmaMps(
        alignment, calibration_.imu, params_.imu.gravity_mps2, frame.t_ns);
  }
  if (previous_frame_t_ns_ && imu_buffer_.covers(*previous_frame_t_ns_, frame.t_ns)) {
    frame.imu_over_feature_interval = std::make_shared<imu::Preintegration>(
        imu_buffer_.integrate(*previous_frame_t_ns_, frame.t_ns, biasOf(state), calibration_.imu));
  }
  if (!init_window_.empty()) {
    frame.imu_from_previous = std::make_shared<imu::Preintegration>(imu_buffer_.integrate(
        init_window_.back().t_ns, frame.t_ns, biasOf(state), calibration_.imu));
  }
  init_window_.push_back(std::move(frame));
}

NavState Pipeline::deadReckon(int64_t t_ns) const {
  const NavState& last = record_.trajectory.back();
  const imu::Preintegration between =
      imu_buffer_.integrate(last.t_ns, t_ns, biasOf(last), calibration_.imu);
  return imu::predictState(last, between, g_w_);
}

void Pipeline::recoverFromFailure(int64_t t_ns, const std::vector<FailureReason>& reasons) {
  ResetRecord reset;
  reset.t_ns = t_ns;
  reset.last_good_t_ns = record_.trajectory.back().t_ns;
  std::string names;
  for (FailureReason r : reasons) {
    reset.reasons.push_back(failureReasonName(r));
    names += (names.empty() ? "" : ", ") + reset.reasons.back();
  }
  reset.reinit.method = init::initMethodName(reinit_params_.method);
  reset.reinit.window_fill = windowFillName(reinit_params_.window_fill);
  spdlog::warn(
      "VIO failure at {:.2f} s ({}): back end reset, dead reckoning from {:.2f} s, "
      "re-initializing",
      nsToSeconds(t_ns - *record_.t_first_ns), names,
      nsToSeconds(reset.last_good_t_ns - *record_.t_first_ns));
  record_.resets.push_back(std::move(reset));
  backend_.reset();
  failure_detector_.reset();
  recovering_ = true;
  stage_ = Stage::kInitializing;
  startPhase("initializing", t_ns);
}

void Pipeline::tryInitialize() {
  init::InitResult result;
  {
    ScopedStageTimer timer(&record_.timing_ms, "init");
    result = init::initialize(recovering_ ? reinit_params_ : params_.init, init_window_,
                              calibration_, g_w_);
  }
  InitRecord& init = record_.resets.empty() ? record_.init : record_.resets.back().reinit;
  ++init.attempts;
  if (!result.success) {
    // Every keyframe is an attempt until one succeeds: the first failure is news, the rest detail.
    spdlog::log(init.attempts == 1 ? spdlog::level::info : spdlog::level::debug,
                "{}initialization attempt {} failed: {}", record_.resets.empty() ? "" : "re-",
                init.attempts, result.failure);
    init.last_failure = result.failure;
    init_window_.erase(init_window_.begin());
    init_window_.front().imu_from_previous.reset();
    return;
  }
  init.success = true;
  init.t_ns = init_window_.back().t_ns;
  init.window_t_start_ns = init_window_.front().t_ns;
  init.window_t_end_ns = init_window_.back().t_ns;
  init.chosen_solution = result.chosen_solution;
  init.scale = result.scale;
  init.homography_inliers = result.homography_inliers;
  init.homography_indicator = result.homography_indicator;
  init.scale_eq8_m = result.scale_eq8_m;
  init.scale_plane_m = result.scale_plane_m;
  init.scale_imu_m = result.scale_imu_m;
  init.scale_imu_sigma_m = result.scale_imu_sigma_m;
  init.scale_source = result.scale_source;
  init.bias_gyro_before_radps = result.bias_gyro_before_radps;
  init.bias_gyro_radps = result.bias.gyro_radps;
  init.pairs = result.pairs;
  spdlog::info("{}initialized ({}) after {} attempt(s), window {:.2f}-{:.2f} s",
               record_.resets.empty() ? "" : "re-", init.method, init.attempts,
               nsToSeconds(*init.window_t_start_ns - *record_.t_first_ns),
               nsToSeconds(*init.window_t_end_ns - *record_.t_first_ns));

  applyInitialization(result.states);
  for (size_t k = 0; k < init_window_.size(); ++k) {
    init::WindowFrame& frame = init_window_[k];
    frame.state = result.states[k];
    if (k > 0) {
      frame.imu_from_previous = std::make_shared<imu::Preintegration>(
          imu_buffer_.integrate(init_window_[k - 1].t_ns, frame.t_ns,
                                biasOf(init_window_[k - 1].state), calibration_.imu));
    }
  }
  {
    ScopedStageTimer timer(&record_.timing_ms, "backend");
    backend_ = std::make_unique<backend::SlidingWindow>(params_.backend, params_.pixel_deviation,
                                                        calibration_, g_w_, params_.imu);
    backend_->initialize(std::move(init_window_));
  }
  init_window_.clear();
  recovering_ = false;
  stage_ = Stage::kVio;
  startPhase("vio", *init.t_ns);
}

void Pipeline::applyInitialization(const std::vector<NavState>& states) {
  auto row =
      std::lower_bound(record_.trajectory.begin(), record_.trajectory.end(), states.front().t_ns,
                       [](const NavState& s, int64_t t_ns) { return s.t_ns < t_ns; });
  size_t k = 0;
  for (; row != record_.trajectory.end() && row->t_ns <= states.back().t_ns; ++row) {
    while (k + 1 < states.size() && states[k + 1].t_ns <= row->t_ns) ++k;
    if (row->t_ns == states[k].t_ns) {
      *row = states[k];
    } else {
      const imu::Preintegration between =
          imu_buffer_.integrate(states[k].t_ns, row->t_ns, biasOf(states[k]), calibration_.imu);
      *row = imu::predictState(states[k], between, g_w_);
    }
  }
}

void Pipeline::startPhase(const char* name, int64_t t_ns) {
  record_.phases.back().t_end_ns = t_ns;
  record_.phases.push_back({name, t_ns, t_ns});
}

void Pipeline::finish() {
  {
    ScopedStageTimer timer(&record_.timing_ms, "imu");
    record_.counts.frames_without_later_imu = imu_only_.finish();
  }
  processReadyFrames();
  record_.counts.features_detected = static_cast<size_t>(max_feature_id_ + 1);
  record_.alignment = imu_only_.alignment();
  if (!record_.phases.empty()) record_.phases.back().t_end_ns = *record_.t_last_ns;
}

}  // namespace hvio::estimator
