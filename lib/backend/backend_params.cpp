#include "backend/backend_params.h"

namespace hvio::backend {

BackendParams loadBackendParams(const ConfigSection& section) {
  BackendParams p;
  section.get("window_size", &p.window_size);
  section.get("max_iterations", &p.max_iterations);
  section.get("huber_sigmas", &p.huber_sigmas);
  section.get("min_track_frames", &p.min_track_frames);
  section.get("min_depth_m", &p.min_depth_m);
  section.get("max_depth_m", &p.max_depth_m);
  section.get("min_triangulation_angle_deg", &p.min_triangulation_angle_deg);
  section.get("min_sigma_px", &p.min_sigma_px);
  section.get("max_sigma_px", &p.max_sigma_px);
  section.get("outlier_px", &p.outlier_px);
  section.get("gauge_sigma_m", &p.gauge_sigma_m);
  section.get("gauge_sigma_rad", &p.gauge_sigma_rad);
  section.get("prior_gyro_bias_radps", &p.prior_gyro_bias_radps);
  section.get("prior_accel_bias_mps2", &p.prior_accel_bias_mps2);
  section.get("num_threads", &p.num_threads);
  section.require("window_size", p.window_size >= 2, "must be >= 2");
  section.require("max_iterations", p.max_iterations >= 1, "must be >= 1");
  section.require("huber_sigmas", p.huber_sigmas > 0.0, "must be > 0");
  section.require("min_track_frames", p.min_track_frames >= 2, "must be >= 2");
  section.require("min_depth_m", p.min_depth_m > 0.0, "must be > 0");
  section.require("max_depth_m", p.max_depth_m > p.min_depth_m, "must be > min_depth_m");
  section.require("min_triangulation_angle_deg", p.min_triangulation_angle_deg > 0.0,
                  "must be > 0");
  section.require("min_sigma_px", p.min_sigma_px > 0.0, "must be > 0");
  section.require("max_sigma_px", p.max_sigma_px >= p.min_sigma_px, "must be >= min_sigma_px");
  section.require("outlier_px", p.outlier_px > 0.0, "must be > 0");
  section.require("gauge_sigma_m", p.gauge_sigma_m > 0.0, "must be > 0");
  section.require("gauge_sigma_rad", p.gauge_sigma_rad > 0.0, "must be > 0");
  section.require("prior_gyro_bias_radps", p.prior_gyro_bias_radps > 0.0, "must be > 0");
  section.require("prior_accel_bias_mps2", p.prior_accel_bias_mps2 > 0.0, "must be > 0");
  section.require("num_threads", p.num_threads >= 1, "must be >= 1");
  return p;
}

}  // namespace hvio::backend
