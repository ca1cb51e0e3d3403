// A smooth analytic body trajectory with exact IMU readings, for IMU tests: p_w_b(t) and
// R_w_b(t) = Exp(phi(t)) are sums of sinusoids (plus a climb), so the angular rate
// w_b = Jr(phi) phi' and the specific force a_b = R^T (p'' - g_w) are exact.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "core/lie.h"
#include "core/measurements.h"
#include "core/time.h"

namespace hvio::test {

class AnalyticTrajectory {
 public:
  explicit AnalyticTrajectory(double gravity_mps2 = 9.81, double scale = 1.0)
      : g_w_(0, 0, -gravity_mps2), scale_(scale) {}

  Vec3 position(double t) const {
    return scale_ * Vec3(0.8 * std::sin(1.1 * t), 0.5 * std::cos(0.7 * t) - 0.5, 0.3 * t * t);
  }
  Vec3 velocity(double t) const {
    return scale_ * Vec3(0.88 * std::cos(1.1 * t), -0.35 * std::sin(0.7 * t), 0.6 * t);
  }
  Vec3 acceleration(double t) const {
    return scale_ * Vec3(-0.968 * std::sin(1.1 * t), -0.245 * std::cos(0.7 * t), 0.6);
  }
  Vec3 rotationVector(double t) const {
    return scale_ * Vec3(0.3 * std::sin(0.9 * t), 0.2 * std::sin(1.3 * t), 0.4 * t);
  }
  Vec3 rotationVectorRate(double t) const {
    return scale_ * Vec3(0.27 * std::cos(0.9 * t), 0.26 * std::cos(1.3 * t), 0.4);
  }
  Quat attitude(double t) const { return expQuat(rotationVector(t)); }

  NavState state(double t, int64_t t_ns) const {
    NavState s;
    s.t_ns = t_ns;
    s.p_w_b = position(t);
    s.q_w_b = attitude(t);
    s.v_w_b = velocity(t);
    return s;
  }

  ImuSample imu(double t, int64_t t_ns) const {
    ImuSample s;
    s.t_ns = t_ns;
    s.w_b_radps = rightJacobianSO3(rotationVector(t)) * rotationVectorRate(t);
    s.a_b_mps2 = attitude(t).conjugate() * (acceleration(t) - g_w_);
    return s;
  }

  // Samples at rate_hz over [t0_s, t1_s], timestamps t0_ns + (t - t0_s) in ns.
  std::vector<ImuSample> samples(double t0_s, double t1_s, double rate_hz, int64_t t0_ns) const {
    std::vector<ImuSample> out;
    const int n = static_cast<int>(std::lround((t1_s - t0_s) * rate_hz));
    for (int k = 0; k <= n; ++k) {
      const double t = t0_s + k / rate_hz;
      out.push_back(imu(t, t0_ns + secondsToNs(k / rate_hz)));
    }
    return out;
  }

  const Vec3& gravity() const { return g_w_; }

 private:
  Vec3 g_w_;
  double scale_;
};

}  // namespace hvio::test
