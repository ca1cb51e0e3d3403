// Stereo feature tracker following VINS-Fusion (paper III.A): Shi-Tomasi detection with a
// minimum-distance mask, pyramidal KLT left(k) -> left(k+1) and left -> right with
// forward-backward checks, fundamental-matrix RANSAC on undistorted coordinates, a stereo
// epipolar and depth test from the calibrated T_c0_c1, persistent ids and keyframe choice.
#pragma once

#include <optional>
#include <unordered_map>
#include <vector>

#include "core/calibration.h"
#include "core/measurements.h"
#include "frontend/corner_detector.h"
#include "frontend/frame_features.h"
#include "frontend/frontend_params.h"
#include "frontend/klt.h"

namespace hvio::frontend {

class FeatureTracker {
 public:
  FeatureTracker(const FrontendParams& params, const Calibration& calibration);

  // Processes the next frame (increasing t_ns). Throws std::invalid_argument on an image that is
  // not 8-bit single channel of the calibrated size.
  FrameFeatures process(const StereoFrame& frame);

 private:
  void trackTemporal(double dt_s, FrameStats* stats);
  // Keeps the inliers of the fundamental matrix between prev_xy and the current tracks.
  void rejectWithRansac(const std::vector<Vec2>& prev_xy, FrameStats* stats);
  void detectNew(const cv::Mat& left, FrameStats* stats);
  void matchStereo(const cv::Mat& right, FrameFeatures* out);
  bool stereoConsistent(const Vec2& xy0, const Vec2& xy1) const;
  void chooseKeyframe(FrameFeatures* out);
  double coverage() const;
  void checkImage(const cv::Mat& image, const CameraModel& model, const char* which) const;

  FrontendParams params_;
  Calibration calibration_;
  Mat3 R_c1_c0_;
  Vec3 t_c1_c0_;
  Mat3 essential_c1_c0_;  // x1^T E x0 = 0 for undistorted normalized [x, y, 1]
  // Pyramids of the current and previous left image and of the right image; kept as members so
  // their buffers are reused from frame to frame.
  Pyramid left_;
  Pyramid previous_left_;
  Pyramid right_;
  cv::Mat equalized_right_;  // stereo_equalize_gain: the right image scaled to the left's mean
  cv::Mat mask_;
  CornerDetector detector_;
  std::vector<cv::Point2f> corners_;
  bool has_previous_ = false;
  int64_t previous_t_ns_ = 0;
  std::vector<FeatureObservation> tracks_;  // current features, right observations unset
  int64_t next_id_ = 0;
  // Left normalized coordinates of the features of the last keyframe, by id.
  std::unordered_map<int64_t, Vec2> keyframe_xy_;
  // stereo_seed: track: each feature's last right match's offset from its point at infinity,
  // and the median of the last frame's offsets (none when the last frame matched none).
  std::unordered_map<int64_t, Vec2> stereo_offset_px_;
  std::optional<Vec2> median_stereo_offset_px_;
  double left_mean_ = 0.0;  // stereo_equalize_gain: the left image's mean intensity
};

}  // namespace hvio::frontend
