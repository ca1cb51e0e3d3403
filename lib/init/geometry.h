// Two-view geometry shared by the initializers: features common to two keyframes, stereo
// triangulation with the calibrated T_c0_c1 and PnP on normalized coordinates.
#pragma once

#include <optional>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/lie.h"
#include "frontend/frame_features.h"

namespace hvio::init {

// Pairs (observation in a, observation in b) of the features with the same id, in a's order.
std::vector<std::pair<const frontend::FeatureObservation*, const frontend::FeatureObservation*>>
commonFeatures(const frontend::FrameFeatures& a, const frontend::FrameFeatures& b);

// The point in cam0 seen at normalized xy_c0 in cam0 and xy_c1 in cam1 (least-squares depths of
// the two rays); nullopt when the rays are near parallel or the point is not in front of both.
std::optional<Vec3> triangulateStereo(const Vec2& xy_c0, const Vec2& xy_c1, const SE3& T_c0_c1);

// Stereo-triangulated point of a feature in its left camera, if it has a right observation.
std::optional<Vec3> triangulateFeature(const frontend::FeatureObservation& f, const SE3& T_c0_c1);

// World points of the stereo features of keyframes (VINS-Fusion's triangulate): each feature
// triangulated once, at the first keyframe where it has a right observation, at that keyframe's
// camera pose.
class StereoMap {
 public:
  explicit StereoMap(const SE3& T_c0_c1) : T_c0_c1_(T_c0_c1) {}

  void add(const frontend::FrameFeatures& frame, const SE3& T_w_c);
  // The map points the frame observes, and their normalized coordinates in it.
  void correspondences(const frontend::FrameFeatures& frame, std::vector<Vec3>* p_w,
                       std::vector<Vec2>* xy) const;

 private:
  SE3 T_c0_c1_;
  std::unordered_map<int64_t, Vec3> p_w_;
};

struct PnpPose {
  SE3 T_c_w;  // camera pose: maps w-coordinates to camera coordinates
  int inliers = 0;
};

// Camera pose from points p_w and their normalized observations xy_c: cv::solvePnPRansac (EPnP
// hypotheses, threshold in normalized units) and Levenberg-Marquardt refinement on the inliers.
// nullopt when RANSAC fails or keeps fewer than min_inliers.
std::optional<PnpPose> solvePnp(const std::vector<Vec3>& p_w, const std::vector<Vec2>& xy_c,
                                double threshold, int min_inliers);

}  // namespace hvio::init
