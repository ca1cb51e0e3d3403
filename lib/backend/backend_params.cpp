#include "backend/backend_params.h"

namespace hvio::backend {

BackendParams loadBackendParams(const ConfigSection& section) {
  BackendParams p;
  section.get("window_size", &p.window_size, atLeast(2));
  section.get("max_iterations", &p.max_iterations, atLeast(1));
  section.get("huber_sigmas", &p.huber_sigmas, greaterThan(0.0));
  section.get("min_track_frames", &p.min_track_frames, atLeast(2));
  section.get("min_depth_m", &p.min_depth_m, greaterThan(0.0));
  section.get("max_depth_m", &p.max_depth_m,
              Check<double>{[&p](double v) { return v > p.min_depth_m; }, "must be > min_depth_m"});
  section.get("min_triangulation_angle_deg", &p.min_triangulation_angle_deg, greaterThan(0.0));
  section.get("min_sigma_px", &p.min_sigma_px, greaterThan(0.0));
  section.get(
      "max_sigma_px", &p.max_sigma_px,
      Check<double>{[&p](double v) { return v >= p.min_sigma_px; }, "must be >= min_sigma_px"});
  section.get("outlier_px", &p.outlier_px, greaterThan(0.0));
  section.get("feature_outlier_px", &p.feature_outlier_px, atLeast(0.0));
  section.get("gauge_sigma_m", &p.gauge_sigma_m, greaterThan(0.0));
  section.get("gauge_sigma_rad", &p.gauge_sigma_rad, greaterThan(0.0));
  section.get("prior_gyro_bias_radps", &p.prior_gyro_bias_radps, greaterThan(0.0));
  section.get("prior_accel_bias_mps2", &p.prior_accel_bias_mps2, greaterThan(0.0));
  section.get("num_threads", &p.num_threads, atLeast(1));
  return p;
}

}  // namespace hvio::backend
