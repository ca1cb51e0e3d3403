// How the visual residuals are weighted (estimator.pixel_deviation.*): a fixed pixel deviation
// as in VINS-Fusion, the paper's dynamic deviation (III.F, eq. 15-20), or hvio's predicted
// variant of it (README.md of this folder, "Pixel deviation").
#pragma once

#include "io/config.h"

namespace hvio::backend {

enum class PixelDeviationMode { kDynamic, kFixed, kPredicted };

struct PixelDeviationParams {
  PixelDeviationMode mode = PixelDeviationMode::kDynamic;
  double fixed_px = 1.5;  // VINS-Mono / VINS-Fusion's constant
  // predicted: the tracker's own noise, added in quadrature to the model's deviation (sigma^2 =
  // sigma_model^2 + tracker_px^2), about the front end's sub-pixel tracking accuracy.
  double tracker_px = 0.5;
  // predicted: Huber threshold in pixels of reprojection error, whatever the residual's sigma
  // (VINS-Fusion's HuberLoss(1) at 1.5 px is 1.5 px).
  double huber_px = 1.5;
};

// Reads estimator.pixel_deviation.*; throws InputError on values out of range.
PixelDeviationParams loadPixelDeviationParams(const ConfigSection& section);

}  // namespace hvio::backend
