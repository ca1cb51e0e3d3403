// What the front end hands to the estimator for one stereo frame.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "core/types.h"

namespace hvio::frontend {

struct RightObservation {
  Vec2 uv_px = Vec2::Zero();
  Vec2 xy = Vec2::Zero();  // undistorted normalized coordinates in cam1
};

struct FeatureObservation {
  int64_t id = 0;             // persistent over the frames the feature is tracked in
  int age = 1;                // frames tracked so far, 1 for a new feature
  Vec2 uv_px = Vec2::Zero();  // left image
  Vec2 xy = Vec2::Zero();     // undistorted normalized coordinates in cam0
  // Measured image velocity from the previous frame (zero for a new feature), in pixels and in
  // normalized coordinates per second, as VINS-Fusion's tracker reports it. The dynamic pixel
  // deviation (paper eq. 18-20) compares the tracked position with the one predicted from the
  // estimated camera motion (eq. 18-19), which the back end computes from the state.
  Vec2 velocity_px_per_s = Vec2::Zero();
  Vec2 velocity_xy_per_s = Vec2::Zero();
  std::optional<RightObservation> right;
};

struct FrameStats {
  int tracked = 0;           // features carried over from the previous frame
  int detected = 0;          // new features this frame
  int stereo_matches = 0;    // features with a right observation
  int rejected_flow = 0;     // lost by KLT or its forward-backward check
  int rejected_ransac = 0;   // temporal outliers of the fundamental-matrix RANSAC
  int rejected_stereo = 0;   // stereo candidates failing KLT, forward-backward, epipolar or depth
  double coverage = 0.0;     // fraction of occupied grid cells, in [0, 1]
  double parallax_px = 0.0;  // average parallax to the last keyframe
  bool keyframe = false;
};

struct FrameFeatures {
  int64_t t_ns = 0;
  std::vector<FeatureObservation> features;
  FrameStats stats;
};

}  // namespace hvio::frontend
