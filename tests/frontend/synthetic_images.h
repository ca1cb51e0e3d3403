// Synthetic images for front-end tests and benchmarks: a multi-scale random texture with a
// fixed seed, and views of it through known affine warps (so the true motion of every pixel is
// known exactly).
#pragma once

#include <cstdint>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "core/calibration.h"
#include "core/types.h"

namespace hvio::test {

// Blob-like texture with corners at several scales, 8-bit gray.
inline cv::Mat makeTexture(cv::Size size, uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat sum(size, CV_32FC1, cv::Scalar(0));
  for (const int scale : {3, 9, 27}) {
    cv::Mat coarse(size.height / scale + 2, size.width / scale + 2, CV_32FC1);
    rng.fill(coarse, cv::RNG::UNIFORM, 0.0, 1.0);
    cv::Mat up;
    cv::resize(coarse, up, cv::Size(), scale, scale, cv::INTER_CUBIC);
    sum += up(cv::Rect(0, 0, size.width, size.height));
  }
  cv::Mat out;
  cv::normalize(sum, sum, 0, 255, cv::NORM_MINMAX);
  sum.convertTo(out, CV_8UC1);
  return out;
}

// 2x3 affine map of texture coordinates to image coordinates: rotation by angle_rad about the
// image centre, then translation by (tx, ty) pixels.
inline cv::Matx23d affine(cv::Size image, double angle_rad, double tx, double ty) {
  const double c = std::cos(angle_rad);
  const double s = std::sin(angle_rad);
  const double cx = image.width / 2.0;
  const double cy = image.height / 2.0;
  return cv::Matx23d(c, -s, cx - c * cx + s * cy + tx, s, c, cy - s * cx - c * cy + ty);
}

// The image of size `image` seeing `texture` through A (texture -> image), bilinear.
inline cv::Mat warpView(const cv::Mat& texture, const cv::Matx23d& A, cv::Size image) {
  cv::Mat out;
  cv::warpAffine(texture, out, cv::Mat(A), image, cv::INTER_LINEAR, cv::BORDER_REFLECT);
  return out;
}

// Where the pixel uv of the view through A lands in the view through B.
inline Vec2 mapBetweenViews(const cv::Matx23d& A, const cv::Matx23d& B, const Vec2& uv) {
  cv::Matx23d A_inv;
  cv::invertAffineTransform(A, A_inv);
  const cv::Vec3d p(uv.x(), uv.y(), 1.0);
  const cv::Vec2d t = A_inv * p;
  const cv::Vec2d q = B * cv::Vec3d(t[0], t[1], 1.0);
  return Vec2(q[0], q[1]);
}

// Undistorted pinhole stereo rig: identical cameras, cam1 baseline_m along cam0's x axis.
inline Calibration pinholeStereo(cv::Size image, double f_px, double baseline_m) {
  Calibration calib;
  const CameraModel model(image.width, image.height,
                          Vec4(f_px, f_px, image.width / 2.0, image.height / 2.0),
                          DistortionModel::kNone, Vec4::Zero());
  calib.cam0.model = model;
  calib.cam1.model = model;
  calib.cam1.T_b_c = SE3(Quat::Identity(), Vec3(baseline_m, 0, 0));
  return calib;
}

}  // namespace hvio::test
