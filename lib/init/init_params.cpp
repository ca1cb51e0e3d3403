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
  section.require("start_height_m", p.start_height_m >= 0.0, "must be >= 0");
  section.require("min_features", p.min_features >= 0, "must be >= 0");
  return p;
}

}  // namespace hvio::init
