#include "backend/pixel_deviation_params.h"

namespace hvio::backend {

const char* pixelDeviationModeName(PixelDeviationMode mode) {
  return mode == PixelDeviationMode::kDynamic ? "dynamic" : "fixed";
}

PixelDeviationParams loadPixelDeviationParams(const ConfigSection& section) {
  PixelDeviationParams p;
  section.getEnum<PixelDeviationMode>(
      "mode", {{"dynamic", PixelDeviationMode::kDynamic}, {"fixed", PixelDeviationMode::kFixed}},
      &p.mode);
  section.get("fixed_px", &p.fixed_px, greaterThan(0.0));
  return p;
}

}  // namespace hvio::backend
