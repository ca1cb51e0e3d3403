#include "init/geometry.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

namespace hvio::init {

std::vector<std::pair<const frontend::FeatureObservation*, const frontend::FeatureObservation*>>
commonFeatures(const frontend::FrameFeatures& a, const frontend::FrameFeatures& b) {
  std::unordered_map<int64_t, const frontend::FeatureObservation*> in_b;
  for (const frontend::FeatureObservation& f : b.features) in_b.emplace(f.id, &f);
  std::vector<std::pair<const frontend::FeatureObservation*, const frontend::FeatureObservation*>>
      out;
  for (const frontend::FeatureObservation& f : a.features) {
    const auto it = in_b.find(f.id);
    if (it != in_b.end()) out.emplace_back(&f, it->second);
  }
  return out;
}

std::optional<Vec3> triangulateStereo(const Vec2& xy_c0, const Vec2& xy_c1, const SE3& T_c0_c1) {
  // z0 * f0 = t + z1 * R f1 with bearings f = [x, y, 1]: two unknown depths, three equations.
  const Vec3 f0(xy_c0.x(), xy_c0.y(), 1.0);
  const Vec3 f1 = T_c0_c1.rotation() * Vec3(xy_c1.x(), xy_c1.y(), 1.0);
  Eigen::Matrix<double, 3, 2> A;
  A << f0, -f1;
  const Mat2 AtA = A.transpose() * A;
  // Rays within ~0.1 degree of parallel (depth beyond ~500 baselines): no usable depth.
  if (AtA.determinant() < 1e-6 * AtA.trace() * AtA.trace()) return std::nullopt;
  const Vec2 z = AtA.ldlt().solve(A.transpose() * T_c0_c1.translation());
  if (!(z[0] > 0.0 && z[1] > 0.0)) return std::nullopt;
  return z[0] * f0;
}

std::optional<Vec3> triangulateFeature(const frontend::FeatureObservation& f, const SE3& T_c0_c1) {
  if (!f.right) return std::nullopt;
  return triangulateStereo(f.xy, f.right->xy, T_c0_c1);
}

void StereoMap::add(const frontend::FrameFeatures& frame, const SE3& T_w_c) {
  for (const frontend::FeatureObservation& f : frame.features) {
    if (p_w_.count(f.id)) continue;
    if (const auto p = triangulateFeature(f, T_c0_c1_)) p_w_.emplace(f.id, T_w_c * *p);
  }
}

void StereoMap::correspondences(const frontend::FrameFeatures& frame, std::vector<Vec3>* p_w,
                                std::vector<Vec2>* xy) const {
  for (const frontend::FeatureObservation& f : frame.features) {
    const auto it = p_w_.find(f.id);
    if (it == p_w_.end()) continue;
    p_w->push_back(it->second);
    xy->push_back(f.xy);
  }
}

std::optional<PnpPose> solvePnp(const std::vector<Vec3>& p_w, const std::vector<Vec2>& xy_c,
                                double threshold, int min_inliers) {
  if (static_cast<int>(p_w.size()) < std::max(min_inliers, 4)) return std::nullopt;
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  for (size_t k = 0; k < p_w.size(); ++k) {
    object.emplace_back(p_w[k].x(), p_w[k].y(), p_w[k].z());
    image.emplace_back(xy_c[k].x(), xy_c[k].y());
  }
  const cv::Mat K = cv::Mat::eye(3, 3, CV_64F);
  cv::Mat rvec;
  cv::Mat tvec;
  std::vector<int> inliers;
  if (!cv::solvePnPRansac(object, image, K, cv::noArray(), rvec, tvec, false, 200, threshold, 0.999,
                          inliers, cv::SOLVEPNP_EPNP) ||
      static_cast<int>(inliers.size()) < min_inliers) {
    return std::nullopt;
  }
  std::vector<cv::Point3d> object_in;
  std::vector<cv::Point2d> image_in;
  for (int k : inliers) {
    object_in.push_back(object[k]);
    image_in.push_back(image[k]);
  }
  cv::solvePnPRefineLM(
      object_in, image_in, K, cv::noArray(), rvec, tvec,
      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 50, 1e-12));
  cv::Mat R_cv;
  cv::Rodrigues(rvec, R_cv);
  Mat3 R_c_w;
  Vec3 t_c_w;
  cv::cv2eigen(R_cv, R_c_w);
  cv::cv2eigen(tvec, t_c_w);
  return PnpPose{SE3(R_c_w, t_c_w), static_cast<int>(inliers.size())};
}

}  // namespace hvio::init
