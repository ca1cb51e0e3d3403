#include "backend/pixel_deviation_params.h"

namespace hvio::backend {

PixelDeviationParams loadPixelDeviationParams(const ConfigSection& section) {
  PixelDeviationParams p;
  section.getEnum<PixelDeviationMode>("mode",
                                      {{"dynamic", PixelDeviationMode::kDynamic},
                                       {"fixed", PixelDeviationMode::kFixed},
                                       {"predicted", PixelDeviationMode::kPredicted}},
                                      &p.mode);
  section.get("fixed_px", &p.fixed_px, greaterThan(0.0));
  section.get("tracker_px", &p.tracker_px, greaterThan(0.0));
  section.get("huber_px", &p.huber_px, greaterThan(0.0));
  return p;
}

}  // namespace hvio::backend
