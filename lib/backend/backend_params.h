// Settings of the sliding-window back end (estimator.backend.*).
#pragma once

#include "io/config.h"

namespace hvio::backend {

struct BackendParams {
  // Frames optimized together after a slide (VINS-Fusion WINDOW_SIZE); the solve holds one more,
  // the newest.
  int window_size = 10;
  int max_iterations = 8;  // VINS-Fusion's NUM_ITERATIONS
  // Huber threshold on the whitened visual residual (pixel error / sigma_px): VINS-Fusion's
  // HuberLoss(1.0) on residuals whitened by 1.5 px.
  double huber_sigmas = 1.0;
  // Features enter the window once they are seen in this many window frames (VINS-Fusion needs 4
  // observations; a stereo pair at the anchor already fixes the depth, so 2 frames suffice).
  int min_track_frames = 2;
  // Triangulated depths outside this range (m) are rejected (the front end's stereo range).
  double min_depth_m = 0.1;
  double max_depth_m = 100.0;
  // Two-view triangulation (features without a stereo match at their anchor) needs this much
  // angle between the rays, else the depth is not observable.
  double min_triangulation_angle_deg = 1.0;
  // Clamp of the dynamic pixel deviation (paper eq. 17, 20 give no floor): a perfectly predicted
  // feature would get sigma = 0, an infinite weight. The floor is about the front end's
  // sub-pixel tracking accuracy (median 0.3-0.5 px, tests/frontend/test_frontend_sim.cpp); the
  // ceiling keeps a feature whose motion the constant-velocity model (eq. 19) does not describe
  // at a small but non-zero weight.
  double min_sigma_px = 0.5;
  double max_sigma_px = 10.0;
  // After a solve, observations whose reprojection error exceeds this (pixels) are dropped, in
  // both weighting modes: VINS-Fusion's 3 sigma of its fixed 1.5 px.
  double outlier_px = 4.5;
  // VINS-Fusion's outliersRejection(): after a solve, a feature whose mean reprojection error
  // over its observations exceeds this (pixels; VINS-Fusion: 3) is removed from the window and
  // ignored in later frames for as long as the front end keeps tracking it. 0: off.
  double feature_outlier_px = 3.0;
  // Stiffness of the 4-DoF gauge prior (position, yaw of the oldest pose) before the first
  // marginalization: far below any measurement's precision, so it fixes the unobservable
  // directions without pulling on the observable ones.
  double gauge_sigma_m = 1e-3;
  double gauge_sigma_rad = 1e-3;
  // Deviation of the biases about the initializer's (the gyroscope's is calibrated by it, the
  // accelerometer's is not): the turn-on bias spread of a consumer MEMS IMU (a few mg).
  double prior_gyro_bias_radps = 0.01;
  double prior_accel_bias_mps2 = 0.1;
  int num_threads = 1;  // results must not depend on the machine: 1 keeps Ceres deterministic
};

// Reads estimator.backend.*; throws InputError on values out of range.
BackendParams loadBackendParams(const ConfigSection& section);

}  // namespace hvio::backend
