// Pinhole camera with radial-tangential (Kalibr "radtan", OpenCV k1 k2 p1 p2) or equidistant
// (Kalibr "equidistant", OpenCV fisheye k1..k4) distortion. Normalized coordinates are the
// undistorted x/z, y/z of a point in the camera frame (paper notation p-bar without its 1).
#pragma once

#include <string>

#include "core/types.h"

namespace hvio {

enum class DistortionModel { kNone, kRadTan, kEquidistant };

// Parses "none", "radial-tangential"/"radtan", "equidistant"/"fisheye"; throws
// std::invalid_argument on anything else.
DistortionModel parseDistortionModel(const std::string& name);
std::string distortionModelName(DistortionModel model);

class CameraModel {
 public:
  CameraModel() = default;
  // intrinsics = [fu, fv, cu, cv] in pixels; distortion = [k1, k2, p1, p2] (radtan) or
  // [k1, k2, k3, k4] (equidistant).
  CameraModel(int width, int height, const Vec4& intrinsics, DistortionModel model,
              const Vec4& distortion);

  int width() const { return width_; }
  int height() const { return height_; }
  const Vec4& intrinsics() const { return intrinsics_; }
  double fu() const { return intrinsics_[0]; }
  double fv() const { return intrinsics_[1]; }
  DistortionModel distortionModel() const { return model_; }
  const Vec4& distortion() const { return distortion_; }

  // Pixel of a point in the camera frame. Returns false (uv untouched) when z <= 0.
  bool project(const Vec3& p_c, Vec2* uv, Mat23* d_uv_d_p_c = nullptr) const;

  // Undistorted normalized coordinate of a pixel, by Gauss-Newton on the distortion model.
  Vec2 pixelToNormalized(const Vec2& uv) const;
  // Bearing [x, y, 1] of a pixel (not unit length).
  Vec3 unproject(const Vec2& uv) const;
  Vec2 normalizedToPixel(const Vec2& xy, Mat2* d_uv_d_xy = nullptr) const;

  // Distortion in normalized coordinates, with its 2x2 Jacobian.
  Vec2 distort(const Vec2& xy, Mat2* d_xyd_d_xy = nullptr) const;
  Vec2 undistort(const Vec2& xy_distorted) const;

  bool isInImage(const Vec2& uv, double border_px = 0.0) const;

 private:
  int width_ = 0;
  int height_ = 0;
  Vec4 intrinsics_ = Vec4::Zero();
  DistortionModel model_ = DistortionModel::kNone;
  Vec4 distortion_ = Vec4::Zero();
};

}  // namespace hvio
