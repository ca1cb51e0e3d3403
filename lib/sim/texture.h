// Procedural, seeded, periodic ground textures with mip-maps for anti-aliased sampling.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "core/types.h"

namespace hvio::sim {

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
  // Bilinear value of the single level whose texel is at least the footprint (no blend
  // between levels: half the cost, for geometry that is sampled many times per ray).
  float sampleCoarserLevel(double x_m, double y_m, double log2_footprint_m) const;
  float mean() const { return mean_; }
  double texelSize() const { return texel_m_; }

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

}  // namespace hvio::sim
