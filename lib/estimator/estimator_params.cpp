#include "estimator/estimator_params.h"

namespace hvio::estimator {

EstimatorParams loadEstimatorParams(const Config& config) {
  const ConfigSection estimator = config.root().child("estimator");
  EstimatorParams p;
  p.frontend = frontend::loadFrontendParams(estimator.child("frontend"));
  p.imu = imu::loadImuParams(estimator.child("imu"));
  p.init = init::loadInitParams(estimator.child("init"));
  p.pixel_deviation = backend::loadPixelDeviationParams(estimator.child("pixel_deviation"));
  p.backend = backend::loadBackendParams(estimator.child("backend"));
  p.failure = loadFailureParams(estimator.child("failure"));
  p.zero_velocity = loadZeroVelocityParams(estimator.child("zero_velocity"));
  return p;
}

}  // namespace hvio::estimator
