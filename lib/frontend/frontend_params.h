// Settings of the stereo feature tracker (VINS-Fusion's routine, paper III.A). Pixel thresholds
// refer to the left image.
#pragma once

#include "io/config.h"

namespace hvio::frontend {

struct FrontendParams {
  // Detection: Shi-Tomasi corners kept min_distance_px apart, up to max_features per frame.
  int max_features = 150;
  double min_distance_px = 30.0;
  double quality_level = 0.01;
  // Pyramidal KLT.
  int klt_window_px = 21;
  int klt_pyramid_levels = 3;
  int klt_max_iterations = 30;
  // A track survives when tracking it back lands within this distance of where it started.
  double forward_backward_px = 0.5;
  // RANSAC on the fundamental matrix of undistorted coordinates (a virtual pinhole with the
  // left camera's focal length), inlier threshold in pixels.
  double ransac_threshold_px = 1.0;
  double ransac_confidence = 0.99;
  // Stereo sanity: distance to the epipolar line from the calibrated T_c0_c1, and the
  // triangulated depth range.
  double stereo_epipolar_px = 2.0;
  double stereo_min_depth_m = 0.1;
  double stereo_max_depth_m = 100.0;
  // Where the right image's search starts (VINS-Fusion: at the left point, zero disparity;
  // hvio: at infinity, which undoes the cameras' rotation). `track` starts a feature matched in
  // the previous frame at its previous disparity and the others at the previous frame's median:
  // at 1.1 m the disparity is ~37 px, which only the coarse pyramid levels reach from zero, where
  // a low-contrast texture (the helipad's apron) is gone.
  enum class StereoSeed { kInfinity, kTrack };
  StereoSeed stereo_seed = StereoSeed::kInfinity;
  // Scale the right image by the ratio of the two images' mean intensities before matching (the
  // simulated right camera's gain differs by 4 %, ~6 DN against 3-5 DN of apron texture).
  bool stereo_equalize_gain = false;
  // Keyframe when the average parallax to the last keyframe reaches keyframe_parallax_px or
  // fewer than keyframe_min_tracks of its features are still tracked (VINS-Fusion: 10 px, 20).
  double keyframe_parallax_px = 10.0;
  int keyframe_min_tracks = 20;
  // Coverage: fraction of the cells of this grid over the left image holding a feature.
  int coverage_grid_cols = 8;
  int coverage_grid_rows = 5;
};

// Reads estimator.frontend.*; throws InputError on values out of range.
FrontendParams loadFrontendParams(const ConfigSection& section);

}  // namespace hvio::frontend
