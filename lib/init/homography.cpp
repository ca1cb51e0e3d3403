#include "init/homography.h"

#include <limits>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

namespace hvio::init {

int selectByNormal(const std::vector<PlaneMotion>& solutions, const std::vector<int>& candidates,
                   const Vec3& n_prior_ci) {
  int best = -1;
  double best_distance = std::numeric_limits<double>::infinity();
  for (int c : candidates) {
    const double distance = (n_prior_ci - solutions[static_cast<size_t>(c)].n_ci).norm();
    // Eq. 5 takes the first of two equally close solutions.
    if (distance < best_distance) {
      best = c;
      best_distance = distance;
    }
  }
  return best;
}

std::optional<HomographyFit> fitHomography(const std::vector<Vec2>& xy_i,
                                           const std::vector<Vec2>& xy_j, double ransac_threshold,
                                           int min_inliers, std::string* failure) {
  const int needed = std::max(min_inliers, 4);
  if (static_cast<int>(xy_i.size()) < needed) {
    *failure = "only " + std::to_string(xy_i.size()) + " common features (need " +
               std::to_string(needed) + ")";
    return std::nullopt;
  }
  std::vector<cv::Point2d> src;
  std::vector<cv::Point2d> dst;
  for (size_t k = 0; k < xy_i.size(); ++k) {
    src.emplace_back(xy_i[k].x(), xy_i[k].y());
    dst.emplace_back(xy_j[k].x(), xy_j[k].y());
  }
  std::vector<uchar> mask;
  const cv::Mat H_cv =
      cv::findHomography(src, dst, cv::RANSAC, ransac_threshold, mask, 2000, 0.999);
  if (H_cv.empty()) {
    *failure = "homography RANSAC found no model";
    return std::nullopt;
  }
  HomographyFit e;
  cv::cv2eigen(H_cv, e.H_j_i);
  // OpenCV's mask comes from the best minimal-sample model, before its refinement on the
  // inliers; with noise that model misjudges the far points, so the inliers are re-decided by
  // eq. 21 under the refined H (the same one-sided transfer error RANSAC thresholds).
  for (size_t k = 0; k < xy_i.size(); ++k) {
    const Vec3 p = e.H_j_i * Vec3(xy_i[k].x(), xy_i[k].y(), 1.0);
    const double indicator = (xy_j[k] - p.head<2>() / p.z()).norm();  // eq. 21
    if (!(p.z() > 0.0 && indicator < ransac_threshold)) continue;
    e.inliers.push_back(k);
    e.indicator.push_back(indicator);
  }
  if (static_cast<int>(e.inliers.size()) < needed) {
    *failure = "only " + std::to_string(e.inliers.size()) + " homography inliers of " +
               std::to_string(xy_i.size()) + " (need " + std::to_string(needed) + ")";
    return std::nullopt;
  }
  return e;
}

std::optional<HomographyEstimate> estimateHomography(const std::vector<Vec2>& xy_i,
                                                     const std::vector<Vec2>& xy_j,
                                                     const Vec3& n_prior_ci,
                                                     double ransac_threshold, int min_inliers,
                                                     std::string* failure) {
  const auto fit = fitHomography(xy_i, xy_j, ransac_threshold, min_inliers, failure);
  if (!fit) return std::nullopt;
  HomographyEstimate e;
  static_cast<HomographyFit&>(e) = *fit;
  cv::Mat H_cv;
  cv::eigen2cv(e.H_j_i, H_cv);
  std::vector<cv::Point2f> before;
  std::vector<cv::Point2f> after;
  for (size_t k : e.inliers) {
    before.emplace_back(static_cast<float>(xy_i[k].x()), static_cast<float>(xy_i[k].y()));
    after.emplace_back(static_cast<float>(xy_j[k].x()), static_cast<float>(xy_j[k].y()));
  }
  std::vector<cv::Mat> rotations;
  std::vector<cv::Mat> translations;
  std::vector<cv::Mat> normals;
  cv::decomposeHomographyMat(H_cv, cv::Mat::eye(3, 3, CV_64F), rotations, translations, normals);
  for (size_t s = 0; s < rotations.size(); ++s) {
    PlaneMotion m;
    cv::cv2eigen(rotations[s], m.R_cj_ci);
    cv::cv2eigen(translations[s], m.t_over_d);
    cv::cv2eigen(normals[s], m.n_ci);
    e.solutions.push_back(m);
  }
  cv::Mat visible;
  cv::filterHomographyDecompByVisibleRefpoints(rotations, normals, before, after, visible);
  for (int r = 0; r < static_cast<int>(visible.total()); ++r) {
    e.visible.push_back(visible.at<int>(r));
  }
  if (e.visible.empty()) {
    *failure = "no homography decomposition has every inlier in front of both cameras";
    return std::nullopt;
  }
  e.chosen = selectByNormal(e.solutions, e.visible, n_prior_ci);
  if (e.chosen < 0) {
    *failure = "no decomposition's normal is comparable with the prior (not finite)";
    return std::nullopt;
  }
  return e;
}

}  // namespace hvio::init
