// How the visual residuals are weighted (estimator.pixel_deviation.*): a fixed pixel deviation
// as in VINS-Fusion, or the paper's dynamic deviation (III.F, eq. 15-20). Only the parameters
// for now: the back end reads them in later work.
#pragma once

#include "io/config.h"

namespace hvio::backend {

enum class PixelDeviationMode { kDynamic, kFixed };

struct PixelDeviationParams {
  PixelDeviationMode mode = PixelDeviationMode::kDynamic;
  double fixed_px = 1.5;  // VINS-Mono / VINS-Fusion's constant
};

// "dynamic" or "fixed", as written in configs.
const char* pixelDeviationModeName(PixelDeviationMode mode);

// Reads estimator.pixel_deviation.*; throws InputError on values out of range.
PixelDeviationParams loadPixelDeviationParams(const ConfigSection& section);

}  // namespace hvio::backend
