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
  section.get("outlier_sigmas", &p.outlier_sigmas);
  section.get("num_threads", &p.num_threads);
  if (p.window_size < 2) throw section.error("window_size", "must be >= 2");
  if (p.max_iterations < 1) throw section.error("max_iterations", "must be >= 1");
  if (!(p.huber_sigmas > 0.0)) throw section.error("huber_sigmas", "must be > 0");
  if (p.min_track_frames < 2) throw section.error("min_track_frames", "must be >= 2");
  if (!(p.min_depth_m > 0.0)) throw section.error("min_depth_m", "must be > 0");
  if (!(p.max_depth_m > p.min_depth_m)) {
    throw section.error("max_depth_m", "must be > min_depth_m");
  }
  if (!(p.min_triangulation_angle_deg > 0.0)) {
    throw section.error("min_triangulation_angle_deg", "must be > 0");
  }
  if (!(p.min_sigma_px > 0.0)) throw section.error("min_sigma_px", "must be > 0");
  if (!(p.max_sigma_px >= p.min_sigma_px)) {
    throw section.error("max_sigma_px", "must be >= min_sigma_px");
  }
  if (!(p.outlier_sigmas > 0.0)) throw section.error("outlier_sigmas", "must be > 0");
  if (p.num_threads < 1) throw section.error("num_threads", "must be >= 1");
  return p;
}

}  // namespace hvio::backend
