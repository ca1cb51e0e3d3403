#include "frontend/frontend_params.h"

namespace hvio::frontend {

FrontendParams loadFrontendParams(const ConfigSection& s) {
  FrontendParams p;
  s.get("max_features", &p.max_features, greaterThan(0));
  s.get("min_distance_px", &p.min_distance_px, atLeast(1.0));
  s.get("quality_level", &p.quality_level, openInterval(0.0, 1.0));
  s.get("klt_window_px", &p.klt_window_px,
        Check<int>{[](int v) { return v >= 5 && v % 2 == 1; }, "must be an odd number >= 5"});
  s.get("klt_pyramid_levels", &p.klt_pyramid_levels, closedInterval(0, 8));
  s.get("klt_max_iterations", &p.klt_max_iterations, greaterThan(0));
  s.get("forward_backward_px", &p.forward_backward_px, greaterThan(0.0));
  s.get("ransac_threshold_px", &p.ransac_threshold_px, greaterThan(0.0));
  s.get("ransac_confidence", &p.ransac_confidence, openInterval(0.0, 1.0));
  s.get("stereo_epipolar_px", &p.stereo_epipolar_px, greaterThan(0.0));
  s.get("stereo_min_depth_m", &p.stereo_min_depth_m, greaterThan(0.0));
  s.get("stereo_max_depth_m", &p.stereo_max_depth_m,
        Check<double>{[&p](double v) { return v > p.stereo_min_depth_m; },
                      "must be > stereo_min_depth_m"});
  s.getEnum<FrontendParams::StereoSeed>("stereo_seed",
                                        {{"infinity", FrontendParams::StereoSeed::kInfinity},
                                         {"track", FrontendParams::StereoSeed::kTrack}},
                                        &p.stereo_seed);
  s.get("stereo_equalize_gain", &p.stereo_equalize_gain);
  s.get("keyframe_parallax_px", &p.keyframe_parallax_px, greaterThan(0.0));
  s.get("keyframe_min_tracks", &p.keyframe_min_tracks, atLeast(0));
  s.get("coverage_grid_cols", &p.coverage_grid_cols, greaterThan(0));
  s.get("coverage_grid_rows", &p.coverage_grid_rows, greaterThan(0));
  return p;
}

}  // namespace hvio::frontend
