#include "estimator/zero_velocity.h"

#include <utility>
#include <vector>

#include "core/statistics.h"
#include "core/time.h"

namespace hvio::estimator {

ZeroVelocityParams loadZeroVelocityParams(const ConfigSection& section) {
  ZeroVelocityParams p;
  section.get("enabled", &p.enabled);
  section.get("window_s", &p.window_s, greaterThan(0.0));
  section.get("max_flow_px_per_s", &p.max_flow_px_per_s, greaterThan(0.0));
  section.get("min_tracks", &p.min_tracks, atLeast(1));
  section.get("sigma_mps", &p.sigma_mps, greaterThan(0.0));
  section.get("position_sigma_m", &p.position_sigma_m, atLeast(0.0));
  return p;
}

ZeroVelocityDetector::ZeroVelocityDetector(const ZeroVelocityParams& params,
                                           const imu::ImuParams& imu)
    : params_(params),
      max_gyro_std_radps_(imu.static_max_gyro_std_radps),
      max_accel_std_mps2_(imu.static_max_accel_std_mps2),
      max_lag_s_(imu.static_duration_s + 0.1) {}

void ZeroVelocityDetector::addImu(const ImuSample& sample) {
  if (!params_.enabled) return;
  samples_.push_back(sample);
  const int64_t keep_from_ns = sample.t_ns - secondsToNs(params_.window_s + max_lag_s_);
  while (samples_.size() > 2 && samples_[1].t_ns <= keep_from_ns) samples_.pop_front();
}

bool ZeroVelocityDetector::imuStill(int64_t t_ns) const {
  const int64_t from_ns = t_ns - secondsToNs(params_.window_s);
  if (samples_.empty() || samples_.front().t_ns > from_ns || samples_.back().t_ns < t_ns) {
    return false;
  }
  // The spreads the static alignment measures its rest by.
  std::vector<Vec3> gyro, accel;
  for (const ImuSample& s : samples_) {
    if (s.t_ns < from_ns || s.t_ns > t_ns) continue;
    gyro.push_back(s.w_b_radps);
    accel.push_back(s.a_b_mps2);
  }
  if (gyro.size() < 2) return false;
  return rmsDeviation(gyro) <= max_gyro_std_radps_ && rmsDeviation(accel) <= max_accel_std_mps2_;
}

bool ZeroVelocityDetector::still(const frontend::FrameFeatures& frame) const {
  if (!params_.enabled || !imuStill(frame.t_ns)) return false;
  std::vector<double> speeds_px_per_s;
  for (const frontend::FeatureObservation& f : frame.features) {
    if (f.age > 1) speeds_px_per_s.push_back(f.velocity_px_per_s.norm());
  }
  if (static_cast<int>(speeds_px_per_s.size()) < params_.min_tracks) return false;
  return median(std::move(speeds_px_per_s)) <= params_.max_flow_px_per_s;
}

}  // namespace hvio::estimator
