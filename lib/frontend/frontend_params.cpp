#include "frontend/frontend_params.h"

namespace hvio::frontend {

FrontendParams loadFrontendParams(const ConfigSection& s) {
  FrontendParams p;
  s.get("max_features", &p.max_features);
  s.get("min_distance_px", &p.min_distance_px);
  s.get("quality_level", &p.quality_level);
  s.get("klt_window_px", &p.klt_window_px);
  s.get("klt_pyramid_levels", &p.klt_pyramid_levels);
  s.get("klt_max_iterations", &p.klt_max_iterations);
  s.get("forward_backward_px", &p.forward_backward_px);
  s.get("ransac_threshold_px", &p.ransac_threshold_px);
  s.get("ransac_confidence", &p.ransac_confidence);
  s.get("stereo_epipolar_px", &p.stereo_epipolar_px);
  s.get("stereo_min_depth_m", &p.stereo_min_depth_m);
  s.get("stereo_max_depth_m", &p.stereo_max_depth_m);
  s.get("keyframe_parallax_px", &p.keyframe_parallax_px);
  s.get("keyframe_min_tracks", &p.keyframe_min_tracks);
  s.get("coverage_grid_cols", &p.coverage_grid_cols);
  s.get("coverage_grid_rows", &p.coverage_grid_rows);
  s.require("max_features", p.max_features > 0, "must be > 0");
  s.require("min_distance_px", p.min_distance_px >= 1.0, "must be >= 1");
  s.require("quality_level", p.quality_level > 0.0 && p.quality_level < 1.0, "must be in (0, 1)");
  s.require("klt_window_px", p.klt_window_px >= 5 && p.klt_window_px % 2 == 1,
            "must be an odd number >= 5");
  s.require("klt_pyramid_levels", p.klt_pyramid_levels >= 0 && p.klt_pyramid_levels <= 8,
            "must be in [0, 8]");
  s.require("klt_max_iterations", p.klt_max_iterations > 0, "must be > 0");
  s.require("forward_backward_px", p.forward_backward_px > 0.0, "must be > 0");
  s.require("ransac_threshold_px", p.ransac_threshold_px > 0.0, "must be > 0");
  s.require("ransac_confidence", p.ransac_confidence > 0.0 && p.ransac_confidence < 1.0,
            "must be in (0, 1)");
  s.require("stereo_epipolar_px", p.stereo_epipolar_px > 0.0, "must be > 0");
  s.require("stereo_min_depth_m", p.stereo_min_depth_m > 0.0, "must be > 0");
  s.require("stereo_max_depth_m", p.stereo_max_depth_m > p.stereo_min_depth_m,
            "must be > stereo_min_depth_m");
  s.require("keyframe_parallax_px", p.keyframe_parallax_px > 0.0, "must be > 0");
  s.require("keyframe_min_tracks", p.keyframe_min_tracks >= 0, "must be >= 0");
  s.require("coverage_grid_cols", p.coverage_grid_cols > 0, "must be > 0");
  s.require("coverage_grid_rows", p.coverage_grid_rows > 0, "must be > 0");
  return p;
}

}  // namespace hvio::frontend
