// Visual-inertial initialization on a window of consecutive keyframes taken once the body has
// reached estimator.init.start_height_m (paper III.C, Fig. 2 orange): the paper's homography
// initializer (III.B-E) or the VINS-Fusion-like stereo PnP baseline. Both keep the world frame
// of the IMU-only phase (gravity -z, origin and yaw from the static alignment): the first frame
// of the window keeps its IMU-only pose and every other pose is expressed relative to it.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/calibration.h"
#include "imu/preintegration.h"
#include "init/init_params.h"
#include "init/window_frame.h"

namespace hvio::init {

// One keyframe pair (k, k + 1) of a successful initialization, for run.json "init" "pairs".
struct PairDiagnostics {
  int homography_inliers = 0;  // 0 for PnP
  // Homography: the angle of the pair's plane normal (decomposed or fitted) to eq. 4's prior.
  std::optional<double> normal_to_prior_deg;
  // The initialized relative body rotation against the gyro's (the pre-integration at the
  // IMU-only phase's bias): 0 with homography_rotation: gyro.
  double rotation_to_gyro_deg = 0.0;
};

struct InitResult {
  bool success = false;
  std::string failure;  // why not (for the log); empty on success

  // On success: one state per window frame (same order and t_ns), biases included, in the world
  // frame of the IMU-only phase.
  std::vector<NavState> states;
  imu::ImuBias bias;  // calibrated biases (gyroscope from the visual rotations)

  // Diagnostics for run.json "init".
  // Homography: the index (into cv::decomposeHomographyMat's four) chosen by eq. 5 for each
  // keyframe pair, oldest first, comma-separated ("1,1,0,..."); "gyro" when the rotations are the
  // gyro's (homography_rotation: gyro, nothing is decomposed); "pnp" for PnP.
  std::string chosen_solution;
  // Homography: eq. 8's s, stacked over the window's pairs, which with OpenCV's normalization
  // (t / d) is the first keyframe's camera distance to the ground plane in metres; empty for PnP.
  std::optional<double> scale;
  // Homography: the measurements of that scale, eq. 8's (null unless scale_source: eq8, the only
  // one that runs PnP), the stereo points' plane distances' (null without enough stereo points)
  // and the IMU alignment's with its standard deviation (null where the window does not
  // determine it); and which one `scale` is: "eq8", "plane" or "imu" (empty for PnP).
  std::optional<double> scale_eq8_m;
  std::optional<double> scale_plane_m;
  std::optional<double> scale_imu_m;
  std::optional<double> scale_imu_sigma_m;
  std::string scale_source;
  // The window's gyro bias before the initializer: the IMU-only phase's (after a reset the back
  // end's last).
  Vec3 bias_gyro_before_radps = Vec3::Zero();
  std::vector<PairDiagnostics> pairs;        // on success, oldest first
  int homography_inliers = 0;                // summed over the keyframe pairs
  std::vector<double> homography_indicator;  // eq. 21 of every inlier, normalized units
  // Homography: keyframes whose velocity stayed the IMU-only one (fewer than
  // params.min_velocity_features tracked features for the motion field, or no IMU over their
  // velocity interval).
  int imu_velocity_frames = 0;
};

// Dispatches on params.method. `window`: consecutive keyframes, oldest first, at least two, each
// after the first with imu_from_previous set, times increasing; otherwise throws
// std::invalid_argument (a programming error). Ordinary data never throws: a failure is
// success = false with the reason. g_w: world gravity (0, 0, -g), for the mean velocity over a
// feature-velocity interval (the accelerometer bias is left to the back end, as in VINS-Fusion's
// stereo initialization).
InitResult initialize(const InitParams& params, const std::vector<WindowFrame>& window,
                      const Calibration& calibration, const Vec3& g_w);

}  // namespace hvio::init
