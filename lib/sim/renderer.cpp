#include "sim/renderer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <thread>

#include <opencv2/core.hpp>

#include "sim/texture_avx2.h"

namespace hvio::sim {
namespace {

constexpr int kCloudTextureSize = 256;
constexpr double kMissAlbedo = 0.5;  // a ray that never meets the ground (not in our scenes)
constexpr int kShadowStepPx = 8;
static_assert(kShadowStepPx % 4 == 0, "sensorFourPixels: four pixels share a shadow sample");

// What the footprint pass of a row needs at the middle pose (CameraRenderer::render).
struct FootprintPass {
  const Vec3* d_w;           // the rays in the world
  const double* t;           // their ranges to the ground
  const Vec3* d_c;           // and in the camera
  const float* pixel_angle;  // rad
  Vec3 o_w;                  // their origin
  double defocus_scale;      // f_px aperture_m
  double inv_focus, spacing_px;
};

// What the sensor pass of a row needs.
struct SensorPass {
  const double* sum;  // albedo summed over the poses
  const float* vignette;
  const float* shadow;  // every kShadowStepPx pixels
  const float* normal;  // unit normal noise, or null
  double dn_scale, poses, read_noise_dn, shot_noise_dn;
};

// The sensor pass for pixel u; sensorFourPixels does this arithmetic in four lanes: change
// both together.
uint8_t sensorPixel(const SensorPass& p, int u) {
  const int k = u / kShadowStepPx;
  const double a = static_cast<double>(u - k * kShadowStepPx) / kShadowStepPx;
  const double irradiance = p.shadow[k] + a * (p.shadow[k + 1] - p.shadow[k]);
  double dn = p.dn_scale * p.vignette[u] * irradiance * p.sum[u] / p.poses;
  if (p.normal != nullptr) {
    const double sigma =
        std::sqrt(p.read_noise_dn * p.read_noise_dn + p.shot_noise_dn * std::max(dn, 0.0));
    dn += sigma * p.normal[u];
  }
  return cv::saturate_cast<uint8_t>(dn);
}

#ifdef HVIO_SIM_AVX2

// The footprint pass for pixels u..u+3 (u a multiple of 4): the scalar loop's arithmetic lane by
// lane, std::max(a, b) as _mm256_max_pd(b, a). An entry from code built for any x86-64.
HVIO_SIM_AVX2_TARGET void footprintsFourPixels(const FootprintPass& p, int u, double* footprint_m,
                                               double* x_m, double* y_m) {
  const Vec3* d = p.d_w + u;
  const __m256d dx = _mm256_setr_pd(d[0].x(), d[1].x(), d[2].x(), d[3].x());
  const __m256d dy = _mm256_setr_pd(d[0].y(), d[1].y(), d[2].y(), d[3].y());
  const __m256d dz = _mm256_setr_pd(d[0].z(), d[1].z(), d[2].z(), d[3].z());
  const Vec3* c = p.d_c + u;
  const __m256d cz = _mm256_setr_pd(c[0].z(), c[1].z(), c[2].z(), c[3].z());
  const __m256d t = _mm256_loadu_pd(p.t + u);
  const __m256d depth = _mm256_mul_pd(t, cz);
  const __m256d defocus =
      _mm256_mul_pd(_mm256_set1_pd(p.defocus_scale),
                    avx2::abs(_mm256_sub_pd(_mm256_div_pd(_mm256_set1_pd(1.0), depth),
                                            _mm256_set1_pd(p.inv_focus))));
  const __m256d filter = _mm256_sqrt_pd(
      _mm256_add_pd(_mm256_add_pd(_mm256_set1_pd(1.0), _mm256_mul_pd(defocus, defocus)),
                    _mm256_set1_pd(p.spacing_px * p.spacing_px)));
  const __m256d pixel_angle = _mm256_cvtps_pd(_mm_loadu_ps(p.pixel_angle + u));
  const __m256d slant = _mm256_sqrt_pd(_mm256_max_pd(_mm256_set1_pd(1e-3), avx2::abs(dz)));
  _mm256_storeu_pd(footprint_m + u,
                   _mm256_div_pd(_mm256_mul_pd(_mm256_mul_pd(t, pixel_angle), filter), slant));
  _mm256_storeu_pd(x_m + u, _mm256_add_pd(_mm256_set1_pd(p.o_w.x()), _mm256_mul_pd(t, dx)));
  _mm256_storeu_pd(y_m + u, _mm256_add_pd(_mm256_set1_pd(p.o_w.y()), _mm256_mul_pd(t, dy)));
}

// The sensor pass for pixels u..u+3 (u a multiple of 4), as footprintsFourPixels;
// cv::saturate_cast<uint8_t> is a conversion in the current rounding (cvRound) then two
// saturating packs. An entry from code built for any x86-64.
HVIO_SIM_AVX2_TARGET void sensorFourPixels(const SensorPass& p, int u, uint8_t* row) {
  const int k = u / kShadowStepPx;
  const double base = static_cast<double>(u - k * kShadowStepPx);
  const __m256d a = _mm256_div_pd(_mm256_add_pd(_mm256_set1_pd(base), _mm256_setr_pd(0, 1, 2, 3)),
                                  _mm256_set1_pd(kShadowStepPx));
  const float step = p.shadow[k + 1] - p.shadow[k];
  const __m256d irradiance =
      _mm256_add_pd(_mm256_set1_pd(p.shadow[k]), _mm256_mul_pd(a, _mm256_set1_pd(step)));
  const __m256d vignette = _mm256_cvtps_pd(_mm_loadu_ps(p.vignette + u));
  __m256d dn = _mm256_div_pd(
      _mm256_mul_pd(_mm256_mul_pd(_mm256_mul_pd(_mm256_set1_pd(p.dn_scale), vignette), irradiance),
                    _mm256_loadu_pd(p.sum + u)),
      _mm256_set1_pd(p.poses));
  if (p.normal != nullptr) {
    const __m256d sigma = _mm256_sqrt_pd(_mm256_add_pd(
        _mm256_set1_pd(p.read_noise_dn * p.read_noise_dn),
        _mm256_mul_pd(_mm256_set1_pd(p.shot_noise_dn), _mm256_max_pd(_mm256_setzero_pd(), dn))));
    dn = _mm256_add_pd(dn, _mm256_mul_pd(sigma, _mm256_cvtps_pd(_mm_loadu_ps(p.normal + u))));
  }
  const __m128i dn_int = _mm256_cvtpd_epi32(dn);
  const int32_t bytes =
      _mm_cvtsi128_si32(_mm_packus_epi16(_mm_packs_epi32(dn_int, dn_int), _mm_setzero_si128()));
  std::memcpy(row + u, &bytes, sizeof bytes);
}

#endif

}  // namespace

Illumination::Illumination(const IlluminationParams& params, uint64_t seed)
    : params_(params),
      clouds_(spectralNoise(kCloudTextureSize, seed + 11, 8.0, 128.0, 1.0),
              params.cloud_scale_m / 32.0, 0.2, Vec2::Zero()),
      // Unit-variance clouds: this threshold leaves about cloud_cover of the ground in shadow
      // (linear fit of the normal quantile, within 0.03 for covers of 0.2-0.8).
      threshold_(1.28 * (1.0 - 2.0 * params.cloud_cover)) {
  std::mt19937_64 rng(seed ^ 0x11111111ull);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * M_PI);
  phase_[0] = phase(rng);
  phase_[1] = phase(rng);
}

double Illumination::gain(double t_s) const {
  const double w = 2.0 * M_PI / params_.gain_period_s;
  return 1.0 + params_.gain_drift * (0.7 * std::sin(w * t_s + phase_[0]) +
                                     0.3 * std::sin(2.7 * w * t_s + phase_[1]));
}

double Illumination::shadow(double x_m, double y_m, double t_s) const {
  if (params_.cloud_shadow_depth <= 0.0) return 1.0;
  const double n =
      clouds_.sampleLevel(0, x_m - params_.wind_mps.x() * t_s, y_m - params_.wind_mps.y() * t_s);
  // Soft shadow edge: the penumbra of a cloud is wide.
  const double x = std::clamp((n - threshold_) / 0.4 + 0.5, 0.0, 1.0);
  return 1.0 - params_.cloud_shadow_depth * x * x * (3.0 - 2.0 * x);
}

CameraRenderer::CameraRenderer(const CameraModel& model, const CameraRenderParams& params,
                               double gain)
    : model_(model), params_(params), gain_(gain) {
  const int w = model.width(), h = model.height();
  bearing_c_.resize(static_cast<size_t>(w) * h);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) bearing_c_[v * w + u] = model.unproject(Vec2(u, v)).normalized();
  }
  pixel_angle_.resize(bearing_c_.size());
  vignette_.resize(bearing_c_.size());
  const double r_corner = std::hypot(0.5 * w, 0.5 * h);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const size_t i = v * w + u;
      const size_t iu = v * w + (u + 1 < w ? u + 1 : u - 1);
      const size_t iv = (v + 1 < h ? v + 1 : v - 1) * w + u;
      const double au = std::acos(std::min(1.0, bearing_c_[i].dot(bearing_c_[iu])));
      const double av = std::acos(std::min(1.0, bearing_c_[i].dot(bearing_c_[iv])));
      pixel_angle_[i] = static_cast<float>(std::sqrt(au * av));
      const double r = std::hypot(u - 0.5 * w, v - 0.5 * h) / r_corner;
      vignette_[i] = static_cast<float>(1.0 - params.vignetting * r * r);
    }
  }
  setRendersFourPixelsAtOnce(true);
}

void CameraRenderer::setRendersFourPixelsAtOnce([[maybe_unused]] bool on) {
#ifdef HVIO_SIM_AVX2
  four_lanes_ = on && avx2::cpuHasAvx2();
#else
  four_lanes_ = false;
#endif
}

double CameraRenderer::imageMotionPx(const Scene& scene, const SE3& T_w_c_begin,
                                     const SE3& T_w_c_end) const {
  const int w = model_.width(), h = model_.height();
  const SE3 T_end_begin = T_w_c_end.inverse() * T_w_c_begin;
  double motion_px = 0.0;
  for (const Vec2& uv : {Vec2(0, 0), Vec2(w - 1, 0), Vec2(0, h - 1), Vec2(w - 1, h - 1),
                         Vec2(0.5 * (w - 1), 0.5 * (h - 1))}) {
    const Vec3 d_c = model_.unproject(uv).normalized();
    double t = 0.0;
    if (!scene.intersect(T_w_c_begin.translation(), T_w_c_begin.quat() * d_c, 0.0, &t)) continue;
    Vec2 uv_end;
    if (model_.project(T_end_begin * (t * d_c), &uv_end)) {
      motion_px = std::max(motion_px, (uv_end - uv).norm());
    }
  }
  return motion_px;
}

int CameraRenderer::blurSamples(const Scene& scene, const SE3& T_w_c_begin,
                                const SE3& T_w_c_end) const {
  const double motion_px = imageMotionPx(scene, T_w_c_begin, T_w_c_end);
  const int n = static_cast<int>(std::ceil(motion_px / params_.blur_sample_spacing_px));
  return std::clamp(n, 1, params_.max_blur_samples);
}

cv::Mat1b CameraRenderer::render(const Scene& scene, const AlbedoCache* albedo_cache,
                                 const Illumination& illumination, const std::vector<SE3>& T_w_c,
                                 double t_s, uint64_t noise_seed) const {
  const int w = model_.width(), h = model_.height();
  const size_t n = T_w_c.size();
  std::vector<Mat3> R_w_c(n);
  std::vector<Vec3> o_w(n);
  for (size_t s = 0; s < n; ++s) {
    R_w_c[s] = T_w_c[s].rotation();
    o_w[s] = T_w_c[s].translation();
  }
  // Image motion between samples not covered by discrete poses widens the texture filter.
  const double spacing_px =
      n > 1 ? imageMotionPx(scene, T_w_c.front(), T_w_c.back()) / static_cast<double>(n) : 0.0;
  const double f_px = 0.5 * (model_.fu() + model_.fv());
  const double aperture_m = params_.aperture_mm * 1e-3;
  const double inv_focus = params_.focus_m > 0.0 ? 1.0 / params_.focus_m : 0.0;
  const double dn_scale = 255.0 * params_.brightness * gain_ * illumination.gain(t_s);
  const size_t mid = n / 2;
  const bool noisy = params_.read_noise_dn > 0.0 || params_.shot_noise_dn > 0.0;
  cv::Mat1b image(h, w);
  // Rows are independent (each has its own noise stream), so any number of threads renders
  // the same image.
  auto render_rows = [&](int v_begin, int v_end) {
    AlbedoSampler albedo(scene, albedo_cache);
    std::vector<Vec3> d_w_mid(w);
    std::vector<double> footprint_per_m(w), t_mid(w), x_m(w), y_m(w), footprint_m(w), sum(w);
    for (int v = v_begin; v < v_end; ++v) {
      cv::RNG rng(noise_seed * 0x9e3779b97f4a7c15ull + static_cast<uint64_t>(v));
      cv::Mat1f normal(1, w);
      if (noisy) rng.fill(normal, cv::RNG::NORMAL, 0.0, 1.0);  // batched: 4x faster per value
      // Cloud shadows change over metres: sample them every kShadowStepPx pixels where the
      // middle pose's rays meet z = 0 and interpolate linearly in between.
      std::vector<float> shadow(w / kShadowStepPx + 2, 1.0f);
      for (int k = 0; k * kShadowStepPx < w + kShadowStepPx; ++k) {
        const int u = std::min(k * kShadowStepPx, w - 1);
        const Vec3 d_w = R_w_c[mid] * bearing_c_[static_cast<size_t>(v) * w + u];
        if (d_w.z() >= 0.0) continue;
        const Vec3 hit = o_w[mid] + (std::max(o_w[mid].z(), 0.0) / -d_w.z()) * d_w;
        shadow[k] = static_cast<float>(illumination.shadow(hit.x(), hit.y(), t_s));
      }
      // The middle pose casts the row's rays against the true geometry; the other sub-exposure
      // poses meet a horizontal plane at the height of that hit (exact on the flat scenes, and
      // on the lawn it keeps the depth of the point being smeared without marching every
      // sample).
      const size_t row_begin = static_cast<size_t>(v) * w;
      for (int u = 0; u < w; ++u) {
        d_w_mid[u] = R_w_c[mid] * bearing_c_[row_begin + u];
        footprint_per_m[u] = pixel_angle_[row_begin + u];
      }
      scene.intersectAll(o_w[mid], d_w_mid.data(), footprint_per_m.data(), w, t_mid.data());
      // In passes over the row, so that each can take four pixels at once: for each pose, where
      // the pixels' rays meet the ground and their footprints there, then the albedo summed
      // over the poses; last the sensor.
      std::fill(sum.begin(), sum.end(), 0.0);
      const FootprintPass footprint_pass{d_w_mid.data(),
                                         t_mid.data(),
                                         bearing_c_.data() + row_begin,
                                         pixel_angle_.data() + row_begin,
                                         o_w[mid],
                                         f_px * aperture_m,
                                         inv_focus,
                                         spacing_px};
      for (size_t s = 0; s < n; ++s) {
        int u = 0;
#ifdef HVIO_SIM_AVX2
        if (s == mid && four_lanes_) {
          for (; u + 4 <= w; u += 4) {
            footprintsFourPixels(footprint_pass, u, footprint_m.data(), x_m.data(), y_m.data());
          }
        }
#endif
        // footprintsFourPixels does this arithmetic in four lanes at the middle pose: change
        // both together.
        for (; u < w; ++u) {
          if (t_mid[u] < 0.0) continue;
          const size_t i = row_begin + u;
          const Vec3& d_c = bearing_c_[i];
          const Vec3 d_w = s == mid ? d_w_mid[u] : Vec3(R_w_c[s] * d_c);
          const double z_hit = o_w[mid].z() + t_mid[u] * d_w_mid[u].z();
          const double t = s == mid ? t_mid[u] : (o_w[s].z() - z_hit) / -d_w.z();
          // Defocus blur circle (thin lens, pixels) at this depth.
          const double depth = t * d_c.z();
          const double defocus_px =
              footprint_pass.defocus_scale * std::abs(1.0 / depth - inv_focus);
          const double filter_px =
              std::sqrt(1.0 + defocus_px * defocus_px + spacing_px * spacing_px);
          // Geometric mean of the footprint's axes on the ground (the long one grows as
          // 1 / cos(incidence)).
          const double pixel_angle = pixel_angle_[i];
          footprint_m[u] =
              t * pixel_angle * filter_px / std::sqrt(std::max(std::abs(d_w.z()), 1e-3));
          x_m[u] = o_w[s].x() + t * d_w.x();
          y_m[u] = o_w[s].y() + t * d_w.y();
        }
        for (u = 0; u < w; u += 4) {
          const int count = std::min(4, w - u);
          const bool four = four_lanes_ && count == 4 && !(t_mid[u] < 0.0) &&
                            !(t_mid[u + 1] < 0.0) && !(t_mid[u + 2] < 0.0) && !(t_mid[u + 3] < 0.0);
          if (four) {
            double a[4];
            albedo.four(&x_m[u], &y_m[u], &footprint_m[u], a);
            for (int k = 0; k < 4; ++k) sum[u + k] += a[k];
            continue;
          }
          for (int k = u; k < u + count; ++k) {
            if (!(t_mid[k] < 0.0)) sum[k] += albedo(x_m[k], y_m[k], footprint_m[k]);
          }
        }
      }
      const SensorPass sensor{sum.data(),
                              vignette_.data() + row_begin,
                              shadow.data(),
                              noisy ? normal[0] : nullptr,
                              dn_scale,
                              static_cast<double>(n),
                              params_.read_noise_dn,
                              params_.shot_noise_dn};
      uint8_t* row = image[v];
      int u = 0;
#ifdef HVIO_SIM_AVX2
      if (four_lanes_) {
        for (; u + 4 <= w; u += 4) sensorFourPixels(sensor, u, row);
      }
#endif
      for (; u < w; ++u) row[u] = sensorPixel(sensor, u);
      for (u = 0; u < w; ++u) {
        if (t_mid[u] < 0.0) {
          row[u] = cv::saturate_cast<uint8_t>(dn_scale * vignette_[row_begin + u] * kMissAlbedo);
        }
      }
    }
  };
  const int threads = std::clamp(params_.threads, 1, h);
  std::vector<std::thread> workers;
  for (int k = 1; k < threads; ++k) {
    workers.emplace_back(render_rows, k * h / threads, (k + 1) * h / threads);
  }
  render_rows(0, h / threads);
  for (std::thread& worker : workers) worker.join();
  return image;
}

}  // namespace hvio::sim
