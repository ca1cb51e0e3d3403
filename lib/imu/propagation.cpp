#include "imu/propagation.h"

#include <stdexcept>

#include "core/lie.h"
#include "core/time.h"

namespace hvio::imu {

ImuSample interpolateImu(const ImuSample& s0, const ImuSample& s1, int64_t t_ns) {
  if (s1.t_ns == s0.t_ns) return s1;
  const double a = static_cast<double>(t_ns - s0.t_ns) / static_cast<double>(s1.t_ns - s0.t_ns);
  ImuSample s;
  s.t_ns = t_ns;
  s.w_b_radps = (1.0 - a) * s0.w_b_radps + a * s1.w_b_radps;
  s.a_b_mps2 = (1.0 - a) * s0.a_b_mps2 + a * s1.a_b_mps2;
  return s;
}

ImuPropagator::ImuPropagator(const NavState& state, const ImuSample& sample, const Vec3& g_w)
    : state_(state), last_(sample), g_w_(g_w) {
  state_.t_ns = sample.t_ns;
}

void ImuPropagator::propagate(const ImuSample& sample) {
  if (sample.t_ns <= last_.t_ns) {
    throw std::invalid_argument("ImuPropagator::propagate: samples must be in increasing time");
  }
  const double dt = nsToSeconds(sample.t_ns - last_.t_ns);
  const Vec3 w = 0.5 * (last_.w_b_radps + sample.w_b_radps) - state_.bias_gyro_radps;
  const Quat q1 = (state_.q_w_b * expQuat(w * dt)).normalized();
  const Vec3 a_w = 0.5 * (state_.q_w_b * (last_.a_b_mps2 - state_.bias_accel_mps2) +
                          q1 * (sample.a_b_mps2 - state_.bias_accel_mps2)) +
                   g_w_;
  state_.p_w_b += state_.v_w_b * dt + 0.5 * a_w * dt * dt;
  state_.v_w_b += a_w * dt;
  state_.q_w_b = q1;
  state_.t_ns = sample.t_ns;
  last_ = sample;
}

}  // namespace hvio::imu
