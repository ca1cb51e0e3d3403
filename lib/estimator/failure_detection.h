// Failure detection of the VIO phase (VINS-Fusion's failureDetection()): after every back-end
// step the new state and the solve are checked; a failure makes the pipeline drop the back end
// and re-initialize from IMU-only dead reckoning (pipeline.h, lib/estimator/README.md).
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "backend/sliding_window.h"
#include "core/measurements.h"
#include "init/init_params.h"
#include "io/config.h"

namespace hvio::estimator {

// estimator.failure.*
struct FailureParams {
  bool enabled = true;
  // A frame whose solve holds fewer features with a depth than this counts as lost: the PnP
  // initializer (init.min_pnp_points) does not trust a pose from fewer points either. The
  // simulated flights keep 60-150 (the front end's budget is 150), so only a real loss of the
  // images gets below it.
  int min_tracked_features = 10;
  // Bias norms beyond any MEMS IMU's (VINS-Fusion's limits): the estimate has diverged.
  double max_accel_bias_mps2 = 2.5;
  double max_gyro_bias_radps = 1.0;
  // Position change between consecutive frames (VINS-Fusion: 5 m).
  double max_position_jump_m = 5.0;
  // Speed no micro air vehicle reaches (the simulated flights stay below 2 m/s, EuRoC below
  // 2.5 m/s).
  double max_speed_mps = 15.0;
  // Consecutive lost frames before a reset; 0: losing the features never resets by itself.
  // Without features the back end propagates on its IMU factors, which is the dead reckoning a
  // reset would do, and it resumes as soon as stereo features return, while a reset must wait
  // for a new window and re-initialize from a dead-reckoned pose. Measured on the oblique
  // asphalt take-off (lib/estimator/README.md) with black images for 1.5, 3 and 5 s: ATE 0.093
  // / 0.111 / 0.303 m riding it out (baseline config) against 0.140 / 0.363 / 0.906 m with a
  // reset after 10 lost frames.
  int lost_frames = 0;
  // The initializer of a re-initialization after a reset ("pnp", "homography"; nullopt:
  // "same", init.method). The homography initialization is a take-off method: it needs
  // translation over the ground plane, so after a reset in a hover it never re-initializes.
  // Stereo PnP needs no parallax (VINS-Fusion re-initializes with it). Measured on the oblique
  // asphalt take-off black for 5 s from 7.5 s with lost_frames 10, which is decelerating into
  // its hover when the images return (lib/estimator/README.md): the paper config re-initializing
  // with its homography failed all 43 attempts and dead-reckoned to the end, ATE 8.873 m; with
  // PnP it re-initializes on its first window, ATE 1.263 m (baseline 0.906 m).
  std::optional<init::InitMethod> reinit_method = init::InitMethod::kPnp;
};

// Reads estimator.failure.*; throws InputError on values out of range.
FailureParams loadFailureParams(const ConfigSection& section);

enum class FailureReason {
  kNonFinite,     // a NaN or infinite state component
  kAccelBias,     // |b_a| > max_accel_bias_mps2
  kGyroBias,      // |b_g| > max_gyro_bias_radps
  kPositionJump,  // |p - p_previous| > max_position_jump_m
  kSpeed,         // |v| > max_speed_mps
  kLostFeatures,  // lost_frames consecutive frames below min_tracked_features
  kSolveFailed,   // Ceres found no usable solution
};

inline constexpr std::array<FailureReason, 7> kFailureReasons = {
    FailureReason::kNonFinite,    FailureReason::kAccelBias, FailureReason::kGyroBias,
    FailureReason::kPositionJump, FailureReason::kSpeed,     FailureReason::kLostFeatures,
    FailureReason::kSolveFailed};

// run.json name: "non_finite", "accel_bias", "gyro_bias", "position_jump", "speed",
// "lost_features", "solve_failed".
const char* failureReasonName(FailureReason reason);

class FailureDetector {
 public:
  explicit FailureDetector(const FailureParams& params) : params_(params) {}

  // previous: the accepted state of the frame before; current: the back end's state of the new
  // frame, solve: its optimization. Returns every reason that applies (empty: healthy); the
  // values of a non-finite state are not checked further. Counts the consecutive lost frames.
  std::vector<FailureReason> check(const NavState& previous, const NavState& current,
                                   const backend::SolveStats& solve);
  // Forgets the lost frames (a new back end).
  void reset() { lost_count_ = 0; }

 private:
  FailureParams params_;
  int lost_count_ = 0;
};

}  // namespace hvio::estimator
