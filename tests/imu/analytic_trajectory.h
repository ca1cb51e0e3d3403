// A smooth analytic body trajectory with exact IMU readings, for IMU tests. The body rests at the
// origin with a constant tilted attitude q_start until t = 0, then p_w_b(t) and
// R_w_b(t) = R_start Exp(phi(t)) follow sums of (1 - cos) terms and a climb, starting from zero
// velocity and rate; the angular rate w_b = Jr(phi) phi' and the specific force
// a_b = R^T (p'' - g_w) are exact.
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
    if (t <= 0.0) return Vec3::Zero();
    return scale_ *
           Vec3(0.8 * (1.0 - std::cos(1.1 * t)), 0.5 * (1.0 - std::cos(0.7 * t)), 0.3 * t * t);
  }
  Vec3 velocity(double t) const {
    if (t <= 0.0) return Vec3::Zero();
    return scale_ * Vec3(0.88 * std::sin(1.1 * t), 0.35 * std::sin(0.7 * t), 0.6 * t);
  }
  Vec3 acceleration(double t) const {
    if (t < 0.0) return Vec3::Zero();
    return scale_ * Vec3(0.968 * std::cos(1.1 * t), 0.245 * std::cos(0.7 * t), 0.6);
  }
  Vec3 rotationVector(double t) const {
    if (t <= 0.0) return Vec3::Zero();
    return scale_ *
           Vec3(0.3 * (1.0 - std::cos(0.9 * t)), 0.2 * (1.0 - std::cos(1.3 * t)), 0.2 * t * t);
  }
  Vec3 rotationVectorRate(double t) const {
    if (t <= 0.0) return Vec3::Zero();
    return scale_ * Vec3(0.27 * std::sin(0.9 * t), 0.26 * std::sin(1.3 * t), 0.4 * t);
  }
  // Tilted by a few degrees and turned by 0.4 rad about the vertical: the start attitude.
  static Quat startAttitude() { return expQuat(Vec3(0.05, -0.03, 0.4)); }
  Quat attitude(double t) const { return startAttitude() * expQuat(rotationVector(t)); }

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
