#include "init/init_params.h"

namespace hvio::init {

const char* initMethodName(InitMethod method) {
  return method == InitMethod::kHomography ? "homography" : "pnp";
}

InitParams loadInitParams(const ConfigSection& section) {
  InitParams p;
  section.getEnum<InitMethod>(
      "method", {{"homography", InitMethod::kHomography}, {"pnp", InitMethod::kPnp}}, &p.method);
  section.get("start_height_m", &p.start_height_m, atLeast(0.0));
  section.getEnum<WindowFill>(
      "window_fill",
      {{"keyframes", WindowFill::kKeyframes}, {"every_frame", WindowFill::kEveryFrame}},
      &p.window_fill);
  // Four correspondences determine a homography and a PnP pose; fewer cannot be checked.
  section.get("min_features", &p.min_features, atLeast(4));
  section.get("min_pnp_points", &p.min_pnp_points, atLeast(4));
  section.get("homography_ransac_px", &p.homography_ransac_px, greaterThan(0.0));
  section.get("pnp_ransac_px", &p.pnp_ransac_px, greaterThan(0.0));
  section.get("max_scale_deviation", &p.max_scale_deviation, greaterThan(0.0));
  section.getEnum<ScaleSource>(
      "scale_source",
      {{"eq8", ScaleSource::kEq8}, {"plane", ScaleSource::kPlane}, {"imu", ScaleSource::kImu}},
      &p.scale_source);
  section.get("min_plane_points", &p.min_plane_points, atLeast(1));
  section.get(
      "imu_scale_fallback", &p.imu_scale_fallback,
      Check<bool>{[&p](bool fallback) { return !fallback || p.scale_source != ScaleSource::kImu; },
                  "needs scale_source: eq8 or plane"});
  section.get("max_imu_scale_sigma", &p.max_imu_scale_sigma, greaterThan(0.0));
  section.getEnum<GyroBiasSource>("gyro_bias",
                                  {{"visual", GyroBiasSource::kVisual},
                                   {"static", GyroBiasSource::kStatic},
                                   {"fused", GyroBiasSource::kFused}},
                                  &p.gyro_bias);
  section.get("visual_rotation_sigma_rad", &p.visual_rotation_sigma_rad, greaterThan(0.0));
  section.getEnum<HomographyRotation>(
      "homography_rotation",
      {{"decomposition", HomographyRotation::kDecomposition}, {"gyro", HomographyRotation::kGyro}},
      &p.homography_rotation);
  // The decomposition's normal is its own; a key that would do nothing is a mistake.
  section.get("fix_prior_normal", &p.fix_prior_normal,
              Check<bool>{[&p](bool fix) {
                            return !fix || p.homography_rotation == HomographyRotation::kGyro;
                          },
                          "needs homography_rotation: gyro"});
  section.get("velocity_huber_px_per_s", &p.velocity_huber_px_per_s, greaterThan(0.0));
  // Three unknowns of the velocity need at least two features (two equations each).
  section.get("min_velocity_features", &p.min_velocity_features, atLeast(2));
  section.getEnum<VelocityFusion>(
      "velocity_fusion",
      {{"replace", VelocityFusion::kReplace}, {"covariance", VelocityFusion::kCovariance}},
      &p.velocity_fusion);
  return p;
}

}  // namespace hvio::init
