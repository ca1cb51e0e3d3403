#include "imu/imu_buffer.h"

#include <algorithm>
#include <stdexcept>

#include "core/lie.h"
#include "core/time.h"
#include "imu/propagation.h"

namespace hvio::imu {

void ImuBuffer::add(const ImuSample& sample) {
  if (!samples_.empty() && sample.t_ns <= samples_.back().t_ns) {
    throw std::invalid_argument("ImuBuffer::add: IMU samples must be in increasing time");
  }
  samples_.push_back(sample);
}

bool ImuBuffer::covers(int64_t t0_ns, int64_t t1_ns) const {
  return !samples_.empty() && t0_ns >= firstTimeNs() && t1_ns <= lastTimeNs() && t0_ns <= t1_ns;
}

size_t ImuBuffer::indexAtOrBefore(int64_t t_ns) const {
  const auto after = std::upper_bound(samples_.begin(), samples_.end(), t_ns,
                                      [](int64_t t, const ImuSample& s) { return t < s.t_ns; });
  return static_cast<size_t>(after - samples_.begin()) - 1;
}

ImuSample ImuBuffer::at(int64_t t_ns) const {
  if (!covers(t_ns, t_ns)) throw std::invalid_argument("ImuBuffer::at: time outside the buffer");
  const size_t k = indexAtOrBefore(t_ns);
  if (samples_[k].t_ns == t_ns || k + 1 == samples_.size()) return samples_[k];
  return interpolateImu(samples_[k], samples_[k + 1], t_ns);
}

std::vector<ImuSample> ImuBuffer::between(int64_t t0_ns, int64_t t1_ns) const {
  if (t0_ns >= t1_ns || !covers(t0_ns, t1_ns)) {
    throw std::invalid_argument("ImuBuffer: interval empty or outside the buffer");
  }
  std::vector<ImuSample> out{at(t0_ns)};
  for (size_t k = indexAtOrBefore(t0_ns) + 1; k < samples_.size() && samples_[k].t_ns < t1_ns;
       ++k) {
    out.push_back(samples_[k]);
  }
  out.push_back(at(t1_ns));
  return out;
}

Preintegration ImuBuffer::integrate(int64_t t0_ns, int64_t t1_ns, const ImuBias& bias,
                                    const ImuCalibration& noise) const {
  const std::vector<ImuSample> samples = between(t0_ns, t1_ns);
  Preintegration preintegration(samples.front(), bias, noise);
  for (size_t k = 1; k < samples.size(); ++k) preintegration.add(samples[k]);
  return preintegration;
}

Vec3 ImuBuffer::meanRateRadps(int64_t t0_ns, int64_t t1_ns) const {
  // The rotation alone, by the pre-integration's mid-point rule.
  const std::vector<ImuSample> samples = between(t0_ns, t1_ns);
  Quat q = Quat::Identity();
  for (size_t k = 1; k < samples.size(); ++k) {
    const double dt_s = nsToSeconds(samples[k].t_ns - samples[k - 1].t_ns);
    q = q * expQuat(0.5 * (samples[k - 1].w_b_radps + samples[k].w_b_radps) * dt_s);
  }
  return logQuat(q) / nsToSeconds(t1_ns - t0_ns);
}

void ImuBuffer::dropBefore(int64_t t_ns) {
  while (samples_.size() > 1 && samples_[1].t_ns <= t_ns) samples_.pop_front();
}

}  // namespace hvio::imu
