// IMU-only dead reckoning of the full navigation state (paper Fig. 2, green part): the mid-point
// rule of the pre-integration applied in the world frame with the state's biases held constant.
#pragma once

#include "core/measurements.h"

namespace hvio::imu {

// The sample at t_ns by linear interpolation between s0 and s1 (s0.t_ns <= t_ns <= s1.t_ns).
ImuSample interpolateImu(const ImuSample& s0, const ImuSample& s1, int64_t t_ns);

class ImuPropagator {
 public:
  // state: the navigation state at `sample.t_ns`; g_w: gravity in the world frame.
  ImuPropagator(const NavState& state, const ImuSample& sample, const Vec3& g_w);

  // Advances the state to sample.t_ns (later than the last sample).
  void propagate(const ImuSample& sample);

  // The rig stands still: position p_w_b and zero velocity from the last sample on (attitude
  // and biases as they are).
  void holdStill(const Vec3& p_w_b) {
    state_.p_w_b = p_w_b;
    state_.v_w_b.setZero();
  }

  const NavState& state() const { return state_; }
  const ImuSample& lastSample() const { return last_; }

 private:
  NavState state_;
  ImuSample last_;
  Vec3 g_w_;
};

}  // namespace hvio::imu
