#include "core/camera.h"

#include <cmath>
#include <stdexcept>

namespace hvio {
namespace {

Vec2 distortRadTan(const Vec4& d, const Vec2& xy, Mat2* J) {
  const double k1 = d[0], k2 = d[1], p1 = d[2], p2 = d[3];
  const double x = xy.x(), y = xy.y();
  const double x2 = x * x, y2 = y * y, xy_ = x * y, r2 = x2 + y2;
  const double radial = 1.0 + k1 * r2 + k2 * r2 * r2;
  Vec2 out(x * radial + 2.0 * p1 * xy_ + p2 * (r2 + 2.0 * x2),
           y * radial + p1 * (r2 + 2.0 * y2) + 2.0 * p2 * xy_);
  if (J) {
    const double d_radial_d_r2 = k1 + 2.0 * k2 * r2;
    (*J)(0, 0) = radial + 2.0 * x2 * d_radial_d_r2 + 2.0 * p1 * y + 6.0 * p2 * x;
    (*J)(0, 1) = 2.0 * x * y * d_radial_d_r2 + 2.0 * p1 * x + 2.0 * p2 * y;
    (*J)(1, 0) = 2.0 * x * y * d_radial_d_r2 + 2.0 * p1 * x + 2.0 * p2 * y;
    (*J)(1, 1) = radial + 2.0 * y2 * d_radial_d_r2 + 6.0 * p1 * y + 2.0 * p2 * x;
  }
  return out;
}

Vec2 distortEquidistant(const Vec4& k, const Vec2& xy, Mat2* J) {
  const double r = xy.norm();
  if (r < 1e-10) {
    if (J) J->setIdentity();
    return xy;
  }
  const double theta = std::atan(r);
  const double t2 = theta * theta;
  const double poly = 1.0 + t2 * (k[0] + t2 * (k[1] + t2 * (k[2] + t2 * k[3])));
  const double theta_d = theta * poly;
  const double scale = theta_d / r;
  if (J) {
    const double d_poly_d_theta =
        theta * (2.0 * k[0] + t2 * (4.0 * k[1] + t2 * (6.0 * k[2] + t2 * 8.0 * k[3])));
    const double d_theta_d_d_theta = poly + theta * d_poly_d_theta;
    const double d_theta_d_r = 1.0 / (1.0 + r * r);
    const double d_scale_d_r = (d_theta_d_d_theta * d_theta_d_r * r - theta_d) / (r * r);
    const Vec2 d_r_d_xy = xy / r;
    *J = scale * Mat2::Identity() + xy * (d_scale_d_r * d_r_d_xy.transpose());
  }
  return scale * xy;
}

}  // namespace

DistortionModel parseDistortionModel(const std::string& name) {
  if (name == "none") return DistortionModel::kNone;
  if (name == "radial-tangential" || name == "radtan") return DistortionModel::kRadTan;
  if (name == "equidistant" || name == "fisheye") return DistortionModel::kEquidistant;
  throw std::invalid_argument("unknown distortion model '" + name +
                              "' (expected none, radial-tangential or equidistant)");
}

std::string distortionModelName(DistortionModel model) {
  switch (model) {
    case DistortionModel::kNone:
      return "none";
    case DistortionModel::kRadTan:
      return "radial-tangential";
    case DistortionModel::kEquidistant:
      return "equidistant";
  }
  return "none";
}

CameraModel::CameraModel(int width, int height, const Vec4& intrinsics, DistortionModel model,
                         const Vec4& distortion)
    : width_(width),
      height_(height),
      intrinsics_(intrinsics),
      model_(model),
      distortion_(distortion) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("camera resolution must be positive");
  if (!(intrinsics[0] > 0.0) || !(intrinsics[1] > 0.0)) {
    throw std::invalid_argument("camera focal lengths must be positive");
  }
}

Vec2 CameraModel::distort(const Vec2& xy, Mat2* d_xyd_d_xy) const {
  switch (model_) {
    case DistortionModel::kRadTan:
      return distortRadTan(distortion_, xy, d_xyd_d_xy);
    case DistortionModel::kEquidistant:
      return distortEquidistant(distortion_, xy, d_xyd_d_xy);
    case DistortionModel::kNone:
      break;
  }
  if (d_xyd_d_xy) d_xyd_d_xy->setIdentity();
  return xy;
}

Vec2 CameraModel::undistort(const Vec2& xy_distorted) const {
  if (model_ == DistortionModel::kNone) return xy_distorted;
  Vec2 xy = xy_distorted;
  for (int iter = 0; iter < 20; ++iter) {
    Mat2 J;
    const Vec2 residual = distort(xy, &J) - xy_distorted;
    const Vec2 step = J.lu().solve(residual);
    xy -= step;
    if (step.squaredNorm() < 1e-24) break;
  }
  return xy;
}

Vec2 CameraModel::normalizedToPixel(const Vec2& xy, Mat2* d_uv_d_xy) const {
  Mat2 J_dist;
  const Vec2 xy_d = distort(xy, d_uv_d_xy ? &J_dist : nullptr);
  if (d_uv_d_xy) {
    d_uv_d_xy->row(0) = fu() * J_dist.row(0);
    d_uv_d_xy->row(1) = fv() * J_dist.row(1);
  }
  return Vec2(fu() * xy_d.x() + intrinsics_[2], fv() * xy_d.y() + intrinsics_[3]);
}

bool CameraModel::project(const Vec3& p_c, Vec2* uv, Mat23* d_uv_d_p_c) const {
  if (!(p_c.z() > 0.0)) return false;
  const double inv_z = 1.0 / p_c.z();
  const Vec2 xy(p_c.x() * inv_z, p_c.y() * inv_z);
  Mat2 J_uv_xy;
  *uv = normalizedToPixel(xy, d_uv_d_p_c ? &J_uv_xy : nullptr);
  if (d_uv_d_p_c) {
    Mat23 J_xy_p;
    J_xy_p << inv_z, 0.0, -xy.x() * inv_z, 0.0, inv_z, -xy.y() * inv_z;
    *d_uv_d_p_c = J_uv_xy * J_xy_p;
  }
  return true;
}

Vec2 CameraModel::pixelToNormalized(const Vec2& uv) const {
  const Vec2 xy_d((uv.x() - intrinsics_[2]) / fu(), (uv.y() - intrinsics_[3]) / fv());
  return undistort(xy_d);
}

Vec3 CameraModel::unproject(const Vec2& uv) const {
  const Vec2 xy = pixelToNormalized(uv);
  return Vec3(xy.x(), xy.y(), 1.0);
}

bool CameraModel::isInImage(const Vec2& uv, double border_px) const {
  return uv.x() >= border_px && uv.y() >= border_px && uv.x() <= width_ - 1 - border_px &&
         uv.y() <= height_ - 1 - border_px;
}

}  // namespace hvio
