#include "init/init_params.h"

namespace hvio::init {

const char* initMethodName(InitMethod method) {
  return method == InitMethod::kHomography ? "homography" : "pnp";
}

InitParams loadInitParams(const ConfigSection& section) {
  InitParams p;
  section.getEnum<InitMethod>(
      "method", {{"homography", InitMethod::kHomography}, {"pnp", InitMethod::kPnp}}, &p.method);
  section.get("start_height_m", &p.start_height_m);
  section.get("min_features", &p.min_features);
  section.get("min_pnp_points", &p.min_pnp_points);
  section.get("homography_ransac_px", &p.homography_ransac_px);
  section.get("pnp_ransac_px", &p.pnp_ransac_px);
  section.get("max_scale_deviation", &p.max_scale_deviation);
  section.get("velocity_huber_px_per_s", &p.velocity_huber_px_per_s);
  section.get("min_velocity_features", &p.min_velocity_features);
  section.require("start_height_m", p.start_height_m >= 0.0, "must be >= 0");
  // Four correspondences determine a homography and a PnP pose; fewer cannot be checked.
  section.require("min_features", p.min_features >= 4, "must be >= 4");
  section.require("min_pnp_points", p.min_pnp_points >= 4, "must be >= 4");
  section.require("homography_ransac_px", p.homography_ransac_px > 0.0, "must be > 0");
  section.require("pnp_ransac_px", p.pnp_ransac_px > 0.0, "must be > 0");
  section.require("max_scale_deviation", p.max_scale_deviation > 0.0, "must be > 0");
  section.require("velocity_huber_px_per_s", p.velocity_huber_px_per_s > 0.0, "must be > 0");
  // Three unknowns of the velocity need at least two features (two equations each).
  section.require("min_velocity_features", p.min_velocity_features >= 2, "must be >= 2");
  return p;
}

}  // namespace hvio::init
