// Settings of the visual-inertial initialization (paper III.B-E; estimator.init.*).
#pragma once

#include "io/config.h"

namespace hvio::init {

enum class InitMethod { kHomography, kPnp };

// Where the homography method's rotation between keyframes comes from.
enum class HomographyRotation {
  kDecomposition,  // the decomposition of H (eq. 3-5), the paper as published
  kGyro,           // the bias-corrected gyro pre-integration (gyro_homography.h), hvio's
};

// Where the homography method's metric scale comes from.
enum class ScaleSource {
  kEq8,    // eq. 6-8: the stereo PnP chain's translations (the paper as published)
  kPlane,  // the stereo points' distances to the plane of each keyframe, no PnP (hvio's)
  kImu,    // the chain aligned with the pre-integrated IMU deltas, no stereo (hvio's, imu_scale.h)
};

// What the initializers do with the gyroscope bias of the IMU-only phase (the static alignment).
enum class GyroBiasSource {
  kVisual,  // replace it by the bias of the visual rotations (VINS-Mono/Fusion, the paper)
  kStatic,  // keep it (after a reset: the back end's last)
  // The visual rotations' bias with the alignment's as a prior, each by its information; without
  // a known deviation of the alignment's (after a reset, a start not at rest) kVisual.
  kFused,
};

// What the homography method does with its motion-field velocity (eq. 9-14).
enum class VelocityFusion {
  kReplace,     // it replaces the IMU-only velocity (the paper)
  kCovariance,  // it is fused with the IMU-only velocity by their covariances (hvio's)
};

// Which frames fill the initializer's window.
enum class WindowFill {
  kKeyframes,   // the front end's keyframes (parallax): the homography needs their baseline
  kEveryFrame,  // every frame until it is full, as VINS-Fusion: stereo PnP needs no parallax,
                // so a rig standing still initializes on its first window_size frames
};

struct InitParams {
  InitMethod method = InitMethod::kHomography;
  // Initialization starts when the body is this high above its start (paper III.C: "a pre-set
  // height, normally less than 3 m"); before that the estimator is IMU-only. 0: at once, from
  // the start at rest.
  double start_height_m = 1.0;
  WindowFill window_fill = WindowFill::kKeyframes;
  // Fewer features common to two keyframes: the homography initialization fails and the
  // estimator stays IMU-only (paper III.C, last paragraph).
  int min_features = 30;
  // Fewer stereo-triangulated points seen in the next keyframe (or PnP inliers): PnP fails, for
  // both methods. Stereo matches are fewer than tracks (on the simulated helipad 12-25 of 150
  // during the climb); VINS-Fusion accepts 4, 10 keeps one outlier from deciding the pose.
  int min_pnp_points = 10;
  // RANSAC thresholds in pixels of cam0; divided by its focal length for the normalized
  // coordinates the estimation works in. The front end's tracks are within ~0.5 px of the truth
  // (lib/frontend figures), so 1 px keeps them and rejects off-plane points and bad tracks.
  double homography_ransac_px = 1.0;
  double pnp_ransac_px = 2.0;
  // Eq. 8's scale (the first keyframe's plane distance in metres) farther than this fraction
  // from the distance its stereo points measure (their median) is absurd: failure.
  double max_scale_deviation = 0.5;
  // Eq. 8 rests on PnP poses good to 1-2 cm against keyframe steps of 5-15 cm, and on the
  // direction of t / d, which shares the normal's error; the plane distance of every keyframe's
  // stereo points (~1 % from 20 points) is a direct measurement of the same scale and needs no
  // PnP, so it also serves where too few stereo points are seen again for PnP.
  ScaleSource scale_source = ScaleSource::kEq8;
  // kPlane: a keyframe with fewer stereo points adds nothing to the scale; none: failure.
  int min_plane_points = 5;
  // kEq8 or kPlane: where that scale fails (too few stereo points for PnP or the plane
  // distances, or eq. 8 far from the stereo plane distance), take the IMU's instead of failing,
  // so the homography path initializes where stereo sees too little (the paper's premise).
  bool imu_scale_fallback = false;
  // The IMU's scale is used only if its standard deviation (from the alignment's residuals) is
  // at most this fraction of it: a window that hardly accelerates leaves it undetermined.
  double max_imu_scale_sigma = 0.05;
  GyroBiasSource gyro_bias = GyroBiasSource::kVisual;
  // kFused: standard deviation of one keyframe pair's visual rotation (per axis). The
  // decomposition's is ~0.5 deg in a climb along the normal (lib/init/README.md), PnP's a few
  // tenths of a degree on the simulated take-offs.
  double visual_rotation_sigma_rad = 0.01;
  // The decomposition's rotation, normal and translation are ambiguous to first order when the
  // camera moves along the plane normal (a vertical climb); with the gyro's rotation H - R =
  // (t / d) n^T is fitted for t / d and n, which that motion does not make ambiguous.
  HomographyRotation homography_rotation = HomographyRotation::kDecomposition;
  // Gyro only: keep the prior normal (eq. 4) and fit t / d alone.
  bool fix_prior_normal = false;
  // Motion-field velocity (eq. 9-14): Huber threshold on the normalized velocity residual, in
  // pixels per second (the front end's finite-difference velocity has ~0.15 px / 0.05 s = 3
  // px/s of noise), and the fewest features with a velocity below which the keyframe keeps its
  // IMU-only velocity.
  double velocity_huber_px_per_s = 5.0;
  int min_velocity_features = 10;
  // kCovariance: the motion field's covariance (its residuals) against the dead reckoning's
  // (WindowFrame::velocity_sigma_mps); where the latter is not known (after a reset, a start not
  // at rest) the motion field replaces it.
  VelocityFusion velocity_fusion = VelocityFusion::kReplace;
};

// "homography" or "pnp", as written in configs and run.json.
const char* initMethodName(InitMethod method);

// Reads estimator.init.*; throws InputError on values out of range.
InitParams loadInitParams(const ConfigSection& section);

}  // namespace hvio::init
