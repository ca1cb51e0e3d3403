#include "eval/alignment.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/SVD>

namespace hvio::eval {
namespace {

Vec3 mean(const std::vector<Vec3>& points) {
  Vec3 sum = Vec3::Zero();
  for (const Vec3& p : points) sum += p;
  return sum / static_cast<double>(points.size());
}

void checkPairs(const std::vector<Vec3>& src, const std::vector<Vec3>& dst, size_t minimum) {
  if (src.size() != dst.size() || src.size() < minimum) {
    throw std::invalid_argument("alignment needs at least " + std::to_string(minimum) +
                                " matched pairs, got " + std::to_string(src.size()));
  }
}

Mat3 rotationZ(double yaw_rad) { return Eigen::AngleAxisd(yaw_rad, Vec3::UnitZ()).matrix(); }

}  // namespace

const char* toString(AlignMethod method) {
  switch (method) {
    case AlignMethod::kPosYaw:
      return "posyaw";
    case AlignMethod::kSe3:
      return "se3";
    case AlignMethod::kSim3:
      return "sim3";
    case AlignMethod::kNone:
      return "none";
  }
  return "none";
}

Sim3 umeyama(const std::vector<Vec3>& src, const std::vector<Vec3>& dst, bool with_scale) {
  checkPairs(src, dst, 3);
  const double n = static_cast<double>(src.size());
  const Vec3 mu_src = mean(src);
  const Vec3 mu_dst = mean(dst);
  Mat3 sigma = Mat3::Zero();  // eq. 38: cross-covariance of dst and src
  double var_src = 0.0;       // eq. 36
  for (size_t i = 0; i < src.size(); ++i) {
    const Vec3 a = src[i] - mu_src;
    sigma += (dst[i] - mu_dst) * a.transpose();
    var_src += a.squaredNorm();
  }
  sigma /= n;
  var_src /= n;
  const Eigen::JacobiSVD<Mat3> svd(sigma, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 S = Mat3::Identity();  // eq. 39: reflection guard
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) S(2, 2) = -1.0;
  Sim3 T;
  T.R = svd.matrixU() * S * svd.matrixV().transpose();                                  // eq. 40
  if (with_scale) T.scale = (svd.singularValues().asDiagonal() * S).trace() / var_src;  // eq. 42
  T.t = mu_dst - T.scale * T.R * mu_src;                                                // eq. 41
  return T;
}

Sim3 fitPosYaw(const std::vector<Vec3>& src, const std::vector<Vec3>& dst) {
  checkPairs(src, dst, 1);
  const Vec3 mu_src = mean(src);
  const Vec3 mu_dst = mean(dst);
  // Maximise sum of (R a) . b over yaw: tan(yaw) = sum(a x b)_z / sum(a . b)_xy.
  double cross = 0.0;
  double dot = 0.0;
  for (size_t i = 0; i < src.size(); ++i) {
    const Vec3 a = src[i] - mu_src;
    const Vec3 b = dst[i] - mu_dst;
    cross += a.x() * b.y() - a.y() * b.x();
    dot += a.x() * b.x() + a.y() * b.y();
  }
  return fitTranslationForYaw(src, dst, std::atan2(cross, dot));
}

Sim3 fitTranslationForYaw(const std::vector<Vec3>& src, const std::vector<Vec3>& dst,
                          double yaw_rad) {
  checkPairs(src, dst, 1);
  Sim3 T;
  T.R = rotationZ(yaw_rad);
  T.t = mean(dst) - T.R * mean(src);
  return T;
}

double horizontalSpread(const std::vector<Vec3>& points) {
  if (points.empty()) return 0.0;
  const Vec3 mu = mean(points);
  double sum = 0.0;
  for (const Vec3& p : points) sum += (p - mu).head<2>().squaredNorm();
  return std::sqrt(sum / static_cast<double>(points.size()));
}

}  // namespace hvio::eval
