// Settings of the visual-inertial initialization (paper III.B-E; estimator.init.*). Only the
// parameters for now: the homography and PnP initializers read them in later work.
#pragma once

#include "io/config.h"

namespace hvio::init {

enum class InitMethod { kHomography, kPnp };

struct InitParams {
  InitMethod method = InitMethod::kHomography;
  // Initialization starts when the body is this high above its start (paper III.C: "a pre-set
  // height, normally less than 3 m"); before that the estimator is IMU-only.
  double start_height_m = 1.0;
  // Fewer tracked features than this: stay IMU-only (paper III.C, last paragraph).
  int min_features = 30;
};

// "homography" or "pnp", as written in configs and run.json.
const char* initMethodName(InitMethod method);

// Reads estimator.init.*; throws InputError on values out of range.
InitParams loadInitParams(const ConfigSection& section);

}  // namespace hvio::init
