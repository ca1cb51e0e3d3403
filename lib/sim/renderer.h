// Per-pixel ray casting of the ground through the camera model: anti-aliased texture
// sampling (mip level from the pixel footprint, widened by defocus), motion blur from poses
// spread over the exposure, time-varying gain, vignetting, moving cloud shadows, shot and read
// noise, 8-bit quantisation.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "core/camera.h"
#include "core/lie.h"
#include "sim/albedo_cache.h"
#include "sim/scene.h"
#include "sim/texture.h"

namespace hvio::sim {

struct IlluminationParams {
  double gain_drift = 0.08;          // relative amplitude of slow exposure/gain changes
  double gain_period_s = 25.0;       // period of the main gain oscillation
  double cloud_shadow_depth = 0.35;  // relative irradiance drop in a cloud's shadow
  double cloud_cover = 0.4;          // approximate fraction of the ground in shadow
  double cloud_scale_m = 60.0;       // typical size of a cloud shadow
  Vec2 wind_mps = Vec2(3.0, 1.5);    // cloud shadow motion over the ground (east, north)
};

class Illumination {
 public:
  Illumination(const IlluminationParams& params, uint64_t seed);
  // Sensor gain factor at t_s (auto-exposure and irradiance drift), around 1.
  double gain(double t_s) const;
  // Irradiance factor at a ground point, 1 in full sun.
  double shadow(double x_m, double y_m, double t_s) const;

 private:
  IlluminationParams params_;
  MipTexture clouds_;
  double phase_[2] = {0.0, 0.0};
  double threshold_ = 0.0;
};

struct CameraRenderParams {
  double exposure_ms = 4.0;             // camera time stamps are the middle of the exposure
  double aperture_mm = 1.0;             // entrance pupil diameter (defocus blur)
  double focus_m = 8.0;                 // focus distance
  double vignetting = 0.3;              // relative irradiance loss in the image corners
  double brightness = 1.1;              // DN = 255 * brightness * gain * irradiance * albedo
  double read_noise_dn = 1.5;           // standard deviation of the read noise
  double shot_noise_dn = 0.08;          // shot-noise variance per DN of signal
  int max_blur_samples = 8;             // sub-exposure poses at most
  double blur_sample_spacing_px = 1.0;  // sub-exposure samples per pixel of image motion
  int threads = 1;                      // rendering threads (the output does not depend on it)
};

class CameraRenderer {
 public:
  // gain: fixed photometric gain of this sensor relative to the nominal (stereo mismatch).
  CameraRenderer(const CameraModel& model, const CameraRenderParams& params, double gain);

  // Largest image motion (pixels) of the ground seen at the image corners and centre between
  // two poses.
  double imageMotionPx(const Scene& scene, const SE3& T_w_c_begin, const SE3& T_w_c_end) const;
  // Number of sub-exposure poses for an exposure from T_w_c_begin to T_w_c_end: enough that
  // consecutive samples move the image by at most blur_sample_spacing_px.
  int blurSamples(const Scene& scene, const SE3& T_w_c_begin, const SE3& T_w_c_end) const;

  // Renders the image seen through poses T_w_c equally spaced over the exposure (one pose:
  // no motion blur). t_s drives the illumination; noise_seed the sensor noise (no noise if
  // read and shot noise are zero). The albedo comes from albedo_cache, a cache of the scene's
  // albedo, or straight from the scene if it is null.
  cv::Mat1b render(const Scene& scene, const AlbedoCache* albedo_cache,
                   const Illumination& illumination, const std::vector<SE3>& T_w_c, double t_s,
                   uint64_t noise_seed) const;

  const CameraModel& model() const { return model_; }
  // Whether the footprint, albedo (through a cache) and sensor passes of a row take four
  // pixels at once in AVX2 lanes: by default on an x86-64 CPU with AVX2. Either way the images
  // are the same to the byte; the switch is for tests and benchmarks.
  bool rendersFourPixelsAtOnce() const { return four_lanes_; }
  void setRendersFourPixelsAtOnce(bool on);

 private:
  CameraModel model_;
  CameraRenderParams params_;
  double gain_;
  std::vector<Vec3> bearing_c_;     // unit ray of every pixel centre
  std::vector<float> pixel_angle_;  // angular size of every pixel, rad
  std::vector<float> vignette_;
  bool four_lanes_ = false;
};

}  // namespace hvio::sim
