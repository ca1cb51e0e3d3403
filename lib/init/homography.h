// Homography between two keyframes of a downward camera over the ground plane (paper III.B-C):
// estimation by RANSAC on normalized coordinates (eq. 2), decomposition into rotation,
// translation over plane distance and normal (eq. 3), the positive-depth test and the choice by
// the prior normal (eq. 4-5), with the eq. 21 indicator of every inlier.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/types.h"

namespace hvio::init {

// One solution of eq. 3 in OpenCV's convention: p_cj = R_cj_ci p_ci + t_cj_ci for points p_ci
// on the plane n_ci^T p_ci = d (d > 0, n_ci unit, pointing from camera i towards the plane), and
// t_over_d = t_cj_ci / d: H = R_cj_ci + t_over_d n_ci^T.
struct PlaneMotion {
  Mat3 R_cj_ci = Mat3::Identity();
  Vec3 t_over_d = Vec3::Zero();
  Vec3 n_ci = Vec3::UnitZ();
};

struct HomographyFit {
  Mat3 H_j_i = Mat3::Identity();  // p-bar_j ~ H p-bar_i (eq. 2), H(2, 2) = 1
  std::vector<size_t> inliers;    // indices of the input correspondences
  std::vector<double> indicator;  // eq. 21 of each inlier, normalized units
};

struct HomographyEstimate : HomographyFit {
  std::vector<PlaneMotion> solutions;  // all solutions of cv::decomposeHomographyMat
  std::vector<int> visible;            // those with every inlier in front of both cameras
  int chosen = -1;                     // index into solutions, by eq. 5
  const PlaneMotion& motion() const { return solutions[static_cast<size_t>(chosen)]; }
};

// Eq. 5: the candidate (an index into solutions) whose normal is closest to n_prior_ci.
int selectByNormal(const std::vector<PlaneMotion>& solutions, const std::vector<int>& candidates,
                   const Vec3& n_prior_ci);

// Eq. 2 on correspondences xy_i[k] <-> xy_j[k] (normalized coordinates): H by RANSAC, the
// inliers those with eq. 21 below ransac_threshold under the refined H. nullopt with *failure
// set when there are fewer than min_inliers (at least 4) correspondences or inliers.
std::optional<HomographyFit> fitHomography(const std::vector<Vec2>& xy_i,
                                           const std::vector<Vec2>& xy_j, double ransac_threshold,
                                           int min_inliers, std::string* failure);

// Eq. 2-5 on correspondences xy_i[k] <-> xy_j[k] (normalized coordinates). n_prior_ci: the prior
// plane normal in camera i in the PlaneMotion convention. Returns nullopt with *failure set when
// fitHomography fails or no solution has every inlier in front.
std::optional<HomographyEstimate> estimateHomography(const std::vector<Vec2>& xy_i,
                                                     const std::vector<Vec2>& xy_j,
                                                     const Vec3& n_prior_ci,
                                                     double ransac_threshold, int min_inliers,
                                                     std::string* failure);

}  // namespace hvio::init
