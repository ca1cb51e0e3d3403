// VINS-Fusion-like sliding-window stereo VIO back end: states of the window frames (pose and
// speed-bias blocks), features as inverse depths in their anchor frame, IMU factors between
// consecutive frames, the three stereo reprojection residuals weighted by a fixed pixel deviation,
// the paper's dynamic one (III.F) or its predicted variant, a Schur-complement prior from the
// marginalized frames.
// README.md of this folder describes the factors, units and the slide.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <vector>

#include <ceres/loss_function.h>

#include "backend/backend_params.h"
#include "backend/gauge_factor.h"
#include "backend/marginalization.h"
#include "backend/pixel_deviation_params.h"
#include "core/calibration.h"
#include "core/measurements.h"
#include "frontend/frame_features.h"
#include "imu/imu_buffer.h"
#include "imu/imu_params.h"
#include "imu/pose_manifold.h"
#include "init/window_frame.h"

namespace hvio::backend {

// Diagnostics of the last optimization (features.csv / run.json).
struct SolveStats {
  int frames = 0;
  int features = 0;                       // features with a depth that entered the solve
  int stereo_residuals = 0;               // type 1: anchor left -> anchor right
  int temporal_residuals = 0;             // type 2: anchor left -> a later frame's left or right
  std::optional<double> median_sigma_px;  // over all visual residuals; none without any
  double min_sigma_px = 0.0;
  double max_sigma_px = 0.0;
  double median_stereo_sigma_px = 0.0;    // type 1 only
  double p90_stereo_sigma_px = 0.0;       // its 90th percentile
  double median_temporal_sigma_px = 0.0;  // type 2 only
  double p90_temporal_sigma_px = 0.0;
  // The visual residuals after the solve, whitened (pixel error / sigma_px): what the weighting
  // made of them (about 1 for a deviation that matches the errors).
  double median_whitened = 0.0;
  double p90_whitened = 0.0;
  int iterations = 0;
  double initial_cost = 0.0;
  double final_cost = 0.0;
  int outliers_removed = 0;  // observations dropped after the solve (> outlier_px)
  int features_removed = 0;  // whole features dropped after the solve (> feature_outlier_px)
  bool has_prior = false;    // a marginalization prior took part (else the gauge and bias priors)
  bool solution_usable = true;  // Ceres' Summary::IsSolutionUsable() (false: the solve failed)
};

class SlidingWindow {
 public:
  // g_w: gravity in the world frame; imu_params: the thresholds for re-doing a pre-integration
  // when the bias estimate moves.
  SlidingWindow(const BackendParams& params, const PixelDeviationParams& pixel_deviation,
                const Calibration& calibration, const Vec3& g_w,
                const imu::ImuParams& imu_params = imu::ImuParams());
  ~SlidingWindow();
  SlidingWindow(const SlidingWindow&) = delete;
  SlidingWindow& operator=(const SlidingWindow&) = delete;

  // Seeds the window with initialized keyframes (in time order, states with biases from the
  // initializer, imu_from_previous set for all but the first) and triangulates their features.
  // Throws std::invalid_argument on fewer than 2 frames, unordered times or a missing
  // pre-integration.
  void initialize(std::vector<init::WindowFrame> keyframes);

  // Adds the next frame (after the newest in time) with its front-end output: pre-integrates the
  // IMU from the newest window frame using `imu` (which must cover oldestTimeNs() to t_ns),
  // predicts the state, optimizes, then slides: if the previous newest frame was not a keyframe
  // it is dropped and its IMU merged (VINS-Fusion MARGIN_SECOND_NEW), otherwise the oldest frame
  // is marginalized once the window holds more than window_size frames (MARGIN_OLD). Returns the
  // optimized state of the added frame. still: the frame is still (its zero-velocity and
  // position-hold factors, init::Stillness, take part while it is in the window). Throws
  // std::logic_error before initialize() and std::invalid_argument on a time not after the
  // newest frame.
  NavState addFrame(int64_t t_ns, const frontend::FrameFeatures& features,
                    const imu::ImuBuffer& imu, std::optional<init::Stillness> still = std::nullopt);

  int64_t oldestTimeNs() const;
  const SolveStats& lastSolve() const { return last_solve_; }
  // Current estimates of the window frames, oldest first.
  std::vector<NavState> states() const;

 private:
  struct Observation {
    Vec2 xy = Vec2::Zero();
    std::optional<Vec2> xy_right;
    // Predicted mode: the observation's distance (pixels) from where the state before the first
    // solve it entered put it, left and right image; set once, then kept.
    std::optional<double> model_px;
    std::optional<double> model_right_px;
    // The left observation a two-view triangulation took the track's depth from: measured
    // against that depth it is close to zero by construction, so it gets no model_px.
    bool fixes_depth = false;
  };
  struct Frame {
    int64_t t_ns = 0;
    bool keyframe = true;
    double pose[imu::kPoseSize] = {0, 0, 0, 0, 0, 0, 1};
    double speed_bias[imu::kSpeedBiasSize] = {};
    std::shared_ptr<imu::Preintegration> imu_from_previous;
    std::map<int64_t, Observation> observations;  // by feature id
    std::optional<init::Stillness> still;
  };
  struct Track {
    Frame* anchor = nullptr;
    double inverse_depth = 0.0;
    bool has_depth = false;
  };
  struct VisualResidual;

  static std::unique_ptr<Frame> makeFrame(int64_t t_ns, const frontend::FrameFeatures& features,
                                          const NavState& state);
  NavState stateOf(const Frame& frame) const;
  // Drops the observations of rejected features from `frame` (the newest) and forgets the ids
  // the front end no longer tracks.
  void dropRejected(Frame& frame);
  // Removes feature `id` from the window: its track and its observations in every frame.
  void removeFeature(int64_t id);
  // Starts a track for every feature first seen in `frame` (the newest).
  void registerTracks(Frame& frame);
  // Removes frames_[index]: its tracks move to their next observation in the window with their
  // depth, the ones seen nowhere else are forgotten.
  void removeFrame(size_t index);
  void triangulate();
  // Depth in the anchor's left camera from its first and last observation, if the rays' angle
  // allows; *last is the frame of the last.
  std::optional<double> triangulateTwoView(int64_t id, const Track& track, Frame** last) const;
  bool eligible(int64_t id, const Track& track) const;
  // Pixel deviations of a track's type-1 and type-2 residuals (fixed, paper eq. 15-20, or the
  // predicted variant), the observations of frame `skip` left out.
  std::pair<double, double> sigmas(int64_t id, const Track& track, const Frame* skip) const;
  // Mean body rate (bias-corrected, rad/s) from window frame `from` to `to` > from: the rotation
  // of their pre-integrations over the time between them.
  Vec3 meanRateRadps(size_t from, size_t to) const;
  // Predicted mode: sets model_px of every observation of an eligible track that has none, from
  // the current states (the newest frame's is the IMU prediction).
  void freezeModelDeviations();
  // The Huber loss of a residual with deviation sigma_px.
  std::unique_ptr<ceres::LossFunction> lossFor(double sigma_px) const;
  // The visual residuals of an eligible track, observations in `skip` left out.
  std::vector<VisualResidual> visualResiduals(int64_t id, Track& track,
                                              const Frame* skip = nullptr) const;
  // The 4-DoF gauge prior (gauge_factor.h) on the oldest pose at its initialized value, until
  // the first marginalization prior holds the gauge.
  ceres::CostFunction* gaugeFactor() const;
  // The prior on the oldest frame's biases at their initialized values (gauge_factor.h), with
  // the gauge until the first marginalization.
  ceres::CostFunction* biasPriorFactor() const;
  // The zero-velocity factor of a still frame (on its speed-bias block); null otherwise.
  static std::unique_ptr<ceres::CostFunction> zeroVelocityFactor(const Frame& frame);
  // The position hold of frames_[k] at frames_[k - 1] (on their poses) when both are still;
  // null otherwise.
  std::unique_ptr<ceres::CostFunction> positionHoldFactor(size_t k) const;
  void optimize();
  void repropagate();
  void marginalizeOldest();
  void dropSecondNewest(const imu::ImuBuffer& imu);

  BackendParams params_;
  PixelDeviationParams pixel_deviation_;
  Calibration calibration_;
  Vec3 g_w_;
  imu::ImuParams imu_params_;
  double f0_px_;  // focal lengths (mean of fu, fv) converting sigma_px to normalized units
  double f1_px_;
  SE3 T_c1_c0_;
  imu::PoseManifold pose_manifold_;
  std::deque<std::unique_ptr<Frame>> frames_;
  std::map<int64_t, Track> tracks_;
  // Features removed as whole-feature outliers, ignored while the front end still tracks them.
  std::set<int64_t> rejected_ids_;
  std::shared_ptr<const MarginalizationPrior> prior_;
  double gauge_pose_[imu::kPoseSize] = {0, 0, 0, 0, 0, 0, 1};
  double prior_speed_bias_[imu::kSpeedBiasSize] = {};
  SolveStats last_solve_;
};

}  // namespace hvio::backend
