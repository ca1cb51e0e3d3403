// All settings of `hvio run`: the `estimator` section of a config (DESIGN §8), one params struct
// per module.
#pragma once

#include "backend/backend_params.h"
#include "backend/pixel_deviation_params.h"
#include "estimator/failure_detection.h"
#include "estimator/zero_velocity.h"
#include "frontend/frontend_params.h"
#include "imu/imu_params.h"
#include "init/init_params.h"
#include "io/config.h"

namespace hvio::estimator {

struct EstimatorParams {
  frontend::FrontendParams frontend;
  imu::ImuParams imu;
  init::InitParams init;
  backend::PixelDeviationParams pixel_deviation;
  backend::BackendParams backend;
  FailureParams failure;
  ZeroVelocityParams zero_velocity;
};

// Reads estimator.{frontend,imu,init,pixel_deviation,backend,failure,zero_velocity}.*; throws
// InputError on a bad value. Unknown keys are reported by the caller's Config::checkAllKeysUsed().
EstimatorParams loadEstimatorParams(const Config& config);

}  // namespace hvio::estimator
