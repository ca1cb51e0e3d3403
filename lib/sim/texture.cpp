#include "sim/texture.h"

#include <cmath>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace hvio::sim {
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

}  // namespace hvio::sim
