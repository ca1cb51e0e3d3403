#include "sim/texture.h"

#include <cmath>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace hvio::sim {
namespace {

// std::floor is a library call on baseline x86-64 (no SSE4.1 rounding); this is inline.
int64_t floorToInt(double x) {
  const auto i = static_cast<int64_t>(x);
  return x < static_cast<double>(i) ? i - 1 : i;
}

}  // namespace

cv::Mat1f spectralNoise(int size, uint64_t seed, double min_wavelength_texels,
                        double max_wavelength_texels, double slope) {
  if (size < 2 || (size & (size - 1)) != 0) {
    throw std::invalid_argument("texture size must be a power of two");
  }
  cv::RNG rng(seed);
  cv::Mat1f white(size, size);
  rng.fill(white, cv::RNG::NORMAL, 0.0, 1.0);
  cv::Mat spectrum;
  cv::dft(white, spectrum, cv::DFT_COMPLEX_OUTPUT);
  for (int r = 0; r < size; ++r) {
    const double fy = (r <= size / 2 ? r : r - size) / static_cast<double>(size);
    auto* row = spectrum.ptr<cv::Vec2f>(r);
    for (int c = 0; c < size; ++c) {
      const double fx = (c <= size / 2 ? c : c - size) / static_cast<double>(size);
      const double f = std::hypot(fx, fy);
      double gain = 0.0;
      if (f > 0.0) {
        const double wavelength = 1.0 / f;
        // Soft band edges avoid ringing from a sharp cut in frequency.
        const double a = min_wavelength_texels / wavelength, b = wavelength / max_wavelength_texels;
        const double lo = 1.0 / (1.0 + a * a * a * a);
        const double hi = 1.0 / (1.0 + b * b * b * b);
        gain = std::exp(slope * std::log(wavelength)) * lo * hi;
      }
      row[c] *= static_cast<float>(gain);
    }
  }
  cv::Mat1f noise;
  cv::idft(spectrum, noise, cv::DFT_REAL_OUTPUT | cv::DFT_SCALE);
  cv::Scalar mean, stddev;
  cv::meanStdDev(noise, mean, stddev);
  noise = (noise - mean[0]) / std::max(stddev[0], 1e-12);
  return noise;
}

MipTexture::MipTexture(const cv::Mat1f& level0, double texel_m, double rotation_rad,
                       const Vec2& offset_m)
    : texel_m_(texel_m),
      inv_texel_m_(1.0 / texel_m),
      log2_texel_m_(std::log2(texel_m)),
      cos_(std::cos(rotation_rad)),
      sin_(std::sin(rotation_rad)),
      offset_texels_(offset_m / texel_m) {
  if (level0.rows != level0.cols || (level0.rows & (level0.rows - 1)) != 0) {
    throw std::invalid_argument("mip texture must be square with a power-of-two size");
  }
  levels_.push_back(level0.clone());
  while (levels_.back().rows > 1) {
    cv::Mat1f half;
    cv::resize(levels_.back(), half, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
    levels_.push_back(half);
  }
  mean_ = levels_.back()(0, 0);
}

float MipTexture::bilinear(int level, double u, double v) const {
  const cv::Mat1f& img = levels_[level];
  const int mask = img.rows - 1;
  // Texel centres sit at integer + 0.5.
  const double x = u - 0.5, y = v - 0.5;
  const int64_t ix = floorToInt(x), iy = floorToInt(y);
  const float ax = static_cast<float>(x - static_cast<double>(ix));
  const float ay = static_cast<float>(y - static_cast<double>(iy));
  const int x0 = static_cast<int>(ix & mask);
  const int y0 = static_cast<int>(iy & mask);
  const int x1 = (x0 + 1) & mask, y1 = (y0 + 1) & mask;
  const float* r0 = img[y0];
  const float* r1 = img[y1];
  const float top = r0[x0] + ax * (r0[x1] - r0[x0]);
  const float bottom = r1[x0] + ax * (r1[x1] - r1[x0]);
  return top + ay * (bottom - top);
}

Vec2 MipTexture::texelCoordinates(double x_m, double y_m) const {
  return Vec2((cos_ * x_m + sin_ * y_m) * inv_texel_m_ + offset_texels_.x(),
              (-sin_ * x_m + cos_ * y_m) * inv_texel_m_ + offset_texels_.y());
}

float MipTexture::sampleCoarserLevel(double x_m, double y_m, double log2_footprint_m) const {
  const int top = static_cast<int>(levels_.size()) - 1;
  const int level =
      std::clamp(static_cast<int>(-floorToInt(log2_texel_m_ - log2_footprint_m)), 0, top);
  const Vec2 uv = texelCoordinates(x_m, y_m);
  if (level == 0) return bilinear(0, uv.x(), uv.y());
  const double scale = 1.0 / static_cast<double>(1 << level);
  return bilinear(level, uv.x() * scale, uv.y() * scale);
}

float MipTexture::sampleLog2(double x_m, double y_m, double log2_footprint_m) const {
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
