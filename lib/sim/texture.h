// Procedural, seeded, periodic ground textures with mip-maps for anti-aliased sampling.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "core/types.h"

namespace hvio::sim {
namespace detail {

// std::floor is a library call on baseline x86-64 (no SSE4.1 rounding); this is inline.
inline int64_t floorToInt(double x) {
  const auto i = static_cast<int64_t>(x);
  return x < static_cast<double>(i) ? i - 1 : i;
}

// Bilinear interpolation between the texels v00 (at the origin), v10 (next in x), v01 (next in
// y) and v11 at fractions (ax, ay).
inline float bilerp(float v00, float v10, float v01, float v11, float ax, float ay) {
  const float top = v00 + ax * (v10 - v00);
  const float bottom = v01 + ax * (v11 - v01);
  return top + ay * (bottom - top);
}

}  // namespace detail

// Periodic noise of a square power-of-two size with a radial power-law spectrum band-limited
// to wavelengths [min_wavelength_texels, max_wavelength_texels]; amplitude ~ wavelength^slope.
// Zero mean, unit standard deviation. Made by filtering white noise in the Fourier domain, so
// it tiles without seams.
cv::Mat1f spectralNoise(int size, uint64_t seed, double min_wavelength_texels,
                        double max_wavelength_texels, double slope);

// A periodic texture laid on the ground plane: texel size in metres, rotated and shifted so
// that layers of different scales never repeat together. Mip levels are 2x2 box averages.
class MipTexture {
 public:
  MipTexture() = default;
  MipTexture(const cv::Mat1f& level0, double texel_m, double rotation_rad, const Vec2& offset_m);

  // Average over a square footprint of side footprint_m around (x, y) (trilinear mip-mapping).
  float sample(double x_m, double y_m, double footprint_m) const {
    return sampleLog2(x_m, y_m, std::log2(std::max(footprint_m, 1e-12)));
  }
  // The same with log2(footprint_m) given, for callers sampling several layers at one point.
  float sampleLog2(double x_m, double y_m, double log2_footprint_m) const;
  // The finest level whose texel is at least footprint_m, ceil(log2(footprint_m / texel)),
  // clamped to the levels, for geometry that reads one level many times per ray. From the bits
  // of the ratio footprint_m * (1 / texel) (no log2): exact for the ratio as rounded, so a
  // footprint of 2^k texels is level k wherever that product rounds to 2^k.
  int coarserLevel(double footprint_m) const;
  // Bilinear value of one level at (x, y) (no blend between levels).
  float sampleLevel(int level, double x_m, double y_m) const;
  float mean() const { return mean_; }
  double texelSize() const { return texel_m_; }
  int levelCount() const { return static_cast<int>(levels_.size()); }

  // What a sampler evaluating sampleLevel at several points at once needs: level-0 texel
  // coordinates are u = (cos x + sin y) / texel + offset_u and v = (-sin x + cos y) / texel +
  // offset_v, a level's are scaled by 2^-level, and its texels are row-major, rows of
  // `row_stride` floats, indices wrapped with `mask`.
  struct Placement {
    double cos, sin, inv_texel_m, offset_u, offset_v;
  };
  struct LevelTexels {
    const float* texels;
    int row_stride, mask;
    double scale;
  };
  Placement placement() const {
    return {cos_, sin_, inv_texel_m_, offset_texels_.x(), offset_texels_.y()};
  }
  LevelTexels levelTexels(int level) const {
    const cv::Mat1f& img = levels_[level];
    return {img[0], static_cast<int>(img.step1()), img.rows - 1,
            1.0 / static_cast<double>(1 << level)};
  }

 private:
  float bilinear(int level, double u, double v) const;
  Vec2 texelCoordinates(double x_m, double y_m) const;

  std::vector<cv::Mat1f> levels_;
  double texel_m_ = 1.0;
  double inv_texel_m_ = 1.0;
  double log2_texel_m_ = 0.0;
  double cos_ = 1.0;
  double sin_ = 0.0;
  Vec2 offset_texels_ = Vec2::Zero();
  float mean_ = 0.0f;
};

// Sampling is inline: rendering calls it ten or more times per pixel and a call costs as much
// as the arithmetic.
inline float MipTexture::bilinear(int level, double u, double v) const {
  const cv::Mat1f& img = levels_[level];
  const int mask = img.rows - 1;
  // Texel centres sit at integer + 0.5.
  const double x = u - 0.5, y = v - 0.5;
  const int64_t ix = detail::floorToInt(x), iy = detail::floorToInt(y);
  const float ax = static_cast<float>(x - static_cast<double>(ix));
  const float ay = static_cast<float>(y - static_cast<double>(iy));
  const int x0 = static_cast<int>(ix & mask);
  const int y0 = static_cast<int>(iy & mask);
  const int x1 = (x0 + 1) & mask, y1 = (y0 + 1) & mask;
  const float* r0 = img[y0];
  const float* r1 = img[y1];
  return detail::bilerp(r0[x0], r0[x1], r1[x0], r1[x1], ax, ay);
}

inline Vec2 MipTexture::texelCoordinates(double x_m, double y_m) const {
  return Vec2((cos_ * x_m + sin_ * y_m) * inv_texel_m_ + offset_texels_.x(),
              (-sin_ * x_m + cos_ * y_m) * inv_texel_m_ + offset_texels_.y());
}

inline int MipTexture::coarserLevel(double footprint_m) const {
  // ratio = m 2^e with m in [1, 2): ceil(log2(ratio)) is e, plus one unless m is 1.
  const double ratio = footprint_m * inv_texel_m_;
  uint64_t bits = 0;
  std::memcpy(&bits, &ratio, sizeof bits);
  constexpr uint64_t kMantissa = (uint64_t{1} << 52) - 1;
  const int e = static_cast<int>((bits >> 52) & 0x7ff) - 1023 + ((bits & kMantissa) != 0 ? 1 : 0);
  return std::clamp(e, 0, static_cast<int>(levels_.size()) - 1);
}

inline float MipTexture::sampleLevel(int level, double x_m, double y_m) const {
  const Vec2 uv = texelCoordinates(x_m, y_m);
  if (level == 0) return bilinear(0, uv.x(), uv.y());
  const double scale = 1.0 / static_cast<double>(1 << level);
  return bilinear(level, uv.x() * scale, uv.y() * scale);
}

inline float MipTexture::sampleLog2(double x_m, double y_m, double log2_footprint_m) const {
  const int top = static_cast<int>(levels_.size()) - 1;
  const double lod = log2_footprint_m - log2_texel_m_;
  if (lod >= top) return mean_;
  const Vec2 uv = texelCoordinates(x_m, y_m);
  const double u = uv.x(), v = uv.y();
  if (lod <= 0.0) return bilinear(0, u, v);
  const int l0 = static_cast<int>(lod);
  const float w = static_cast<float>(lod - l0);
  const double s0 = 1.0 / static_cast<double>(1 << l0);
  const float a = bilinear(l0, u * s0, v * s0);
  const float b = bilinear(l0 + 1, u * s0 * 0.5, v * s0 * 0.5);
  return a + w * (b - a);
}

}  // namespace hvio::sim
