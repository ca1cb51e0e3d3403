#include "sim/trajectory.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace hvio::sim {
namespace {

constexpr int kVibrationAxes = 6;

// Septic Hermite segment with zero acceleration and jerk at both ends (so that the tilt, which
// follows the acceleration, has continuous rates): value and time derivatives 1..3 at s in
// [0, 1] of a segment of length T.
Vec4 septicHermite(double p0, double v0, double p1, double v1, double T, double s) {
  const double V0 = v0 * T, A = p1 - p0 - V0, B = (v1 - v0) * T;
  const double c4 = 35.0 * A - 15.0 * B, c5 = -84.0 * A + 39.0 * B;
  const double c6 = 70.0 * A - 34.0 * B, c7 = -20.0 * A + 10.0 * B;
  const double s2 = s * s, s3 = s2 * s, s4 = s3 * s;
  const double value = p0 + V0 * s + s4 * (c4 + s * (c5 + s * (c6 + s * c7)));
  const double d1 = V0 + s3 * (4.0 * c4 + s * (5.0 * c5 + s * (6.0 * c6 + s * 7.0 * c7)));
  const double d2 = s2 * (12.0 * c4 + s * (20.0 * c5 + s * (30.0 * c6 + s * 42.0 * c7)));
  const double d3 = s * (24.0 * c4 + s * (60.0 * c5 + s * (120.0 * c6 + s * 210.0 * c7)));
  return Vec4(value, d1 / T, d2 / (T * T), d3 / (T * T * T));
}

// Quintic smoothstep 0 -> 1 over [t_on, t_on + ramp]: value, first and second derivative.
Vec3 smoothstep(double t_s, double t_on, double ramp_s) {
  const double x = std::clamp((t_s - t_on) / ramp_s, 0.0, 1.0);
  return Vec3(x * x * x * (10.0 - 15.0 * x + 6.0 * x * x),
              30.0 * x * x * (1.0 - x) * (1.0 - x) / ramp_s,
              60.0 * x * (1.0 - x) * (1.0 - 2.0 * x) / (ramp_s * ramp_s));
}

// d/dt atan2(u, w) given the derivatives of u and w.
double atan2Rate(double u, double du, double w, double dw) {
  return (du * w - u * dw) / (u * u + w * w);
}

}  // namespace

Vec3 TrajectoryPoint::specificForce(double gravity_mps2) const {
  return q_w_b.conjugate() * (a_w_b + Vec3(0.0, 0.0, gravity_mps2));
}

Trajectory::Trajectory(std::vector<Waypoint> waypoints, const VibrationParams& vibration,
                       double gravity_mps2, uint64_t seed)
    : waypoints_(std::move(waypoints)), vibration_(vibration), gravity_mps2_(gravity_mps2) {
  if (waypoints_.size() < 2) throw std::invalid_argument("a trajectory needs two waypoints");
  for (size_t i = 1; i < waypoints_.size(); ++i) {
    if (!(waypoints_[i].t_s > waypoints_[i - 1].t_s)) {
      throw std::invalid_argument("waypoint times must increase strictly");
    }
  }
  const size_t n = waypoints_.size();
  for (int axis = 0; axis < 4; ++axis) {
    Channel& c = channels_[axis];
    for (const Waypoint& w : waypoints_) c.value.push_back(axis < 3 ? w.p_w_b[axis] : w.yaw_rad);
    c.rate.assign(n, 0.0);
    for (size_t i = 1; i + 1 < n; ++i) {
      const double prev = c.value[i] - c.value[i - 1], next = c.value[i + 1] - c.value[i];
      // Holds and extrema stop on the axis, so the spline never overshoots a waypoint.
      if (prev * next <= 0.0) continue;
      const double t_prev = waypoints_[i].t_s - waypoints_[i - 1].t_s;
      const double t_next = waypoints_[i + 1].t_s - waypoints_[i].t_s;
      // The septic segment stays monotonic while each end velocity times the segment time is
      // below ~1.9 times its rise (worst case: equal end velocities); 1.5 keeps a margin.
      const double limit = 1.5 * std::min(std::abs(prev) / t_prev, std::abs(next) / t_next);
      c.rate[i] = std::clamp((c.value[i + 1] - c.value[i - 1]) / (t_prev + t_next), -limit, limit);
    }
  }
  lift_off_s_ = endTime();
  for (size_t i = 1; i < n; ++i) {
    if (waypoints_[i].p_w_b != waypoints_[0].p_w_b ||
        waypoints_[i].yaw_rad != waypoints_[0].yaw_rad) {
      lift_off_s_ = waypoints_[i - 1].t_s;
      break;
    }
  }
  std::mt19937_64 rng(seed ^ 0x5eed7a9ecull);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * M_PI);
  for (size_t i = 0; i < kVibrationAxes * vibration_.frequencies_hz.size(); ++i) {
    phases_.push_back(phase(rng));
  }
}

Vec4 Trajectory::evalChannel(const Channel& channel, double t_s) const {
  if (t_s <= waypoints_.front().t_s) return Vec4(channel.value.front(), 0.0, 0.0, 0.0);
  if (t_s >= endTime()) return Vec4(channel.value.back(), 0.0, 0.0, 0.0);
  const auto it = std::upper_bound(waypoints_.begin(), waypoints_.end(), t_s,
                                   [](double t, const Waypoint& w) { return t < w.t_s; });
  const size_t i = static_cast<size_t>(it - waypoints_.begin()) - 1;
  const double T = waypoints_[i + 1].t_s - waypoints_[i].t_s;
  return septicHermite(channel.value[i], channel.rate[i], channel.value[i + 1], channel.rate[i + 1],
                       T, (t_s - waypoints_[i].t_s) / T);
}

TrajectoryPoint Trajectory::evaluate(double t_s) const {
  Vec4 axis[3];
  for (int k = 0; k < 3; ++k) axis[k] = evalChannel(channels_[k], t_s);
  const Vec4 yaw = evalChannel(channels_[3], t_s);

  // Vibration: per axis sum of sinusoids times a smooth envelope, differentiated exactly.
  Eigen::Matrix<double, kVibrationAxes, 3> vib = Eigen::Matrix<double, kVibrationAxes, 3>::Zero();
  const Vec3 env = smoothstep(t_s, lift_off_s_ - vibration_.spinup_s, vibration_.ramp_s);
  if (env[0] > 0.0 || env[1] != 0.0) {
    const size_t nf = vibration_.frequencies_hz.size();
    for (int a = 0; a < kVibrationAxes; ++a) {
      const double amp = a < 3 ? vibration_.amplitude_m : vibration_.amplitude_rad;
      double s = 0.0, ds = 0.0, dds = 0.0;
      for (size_t f = 0; f < nf; ++f) {
        const double w = 2.0 * M_PI * vibration_.frequencies_hz[f];
        const double arg = w * t_s + phases_[a * nf + f];
        s += amp * std::sin(arg);
        ds += amp * w * std::cos(arg);
        dds -= amp * w * w * std::sin(arg);
      }
      vib(a, 0) = env[0] * s;
      vib(a, 1) = env[1] * s + env[0] * ds;
      vib(a, 2) = env[2] * s + 2.0 * env[1] * ds + env[0] * dds;
    }
  }

  TrajectoryPoint out;
  Vec3 jerk;
  for (int k = 0; k < 3; ++k) {
    out.p_w_b[k] = axis[k][0] + vib(k, 0);
    out.v_w_b[k] = axis[k][1] + vib(k, 1);
    out.a_w_b[k] = axis[k][2] + vib(k, 2);
    jerk[k] = axis[k][3];
  }

  // Roll and pitch align the thrust with the manoeuvre acceleration (not the vibration) in
  // the yaw frame: thrust = a + g_up, R = Rz(yaw) Ry(pitch) Rx(roll), body z along thrust.
  const double psi = yaw[0], dpsi = yaw[1];
  const double c = std::cos(psi), s = std::sin(psi);
  const double ax = axis[0][2], ay = axis[1][2];
  const double a_fwd = c * ax + s * ay, a_lat = -s * ax + c * ay;
  const double da_fwd = c * jerk[0] + s * jerk[1] + dpsi * a_lat;
  const double da_lat = -s * jerk[0] + c * jerk[1] - dpsi * a_fwd;
  const double f_up = axis[2][2] + gravity_mps2_, df_up = jerk[2];
  const double pitch = std::atan2(a_fwd, f_up);
  const double dpitch = atan2Rate(a_fwd, da_fwd, f_up, df_up);
  const double w_len = std::hypot(a_fwd, f_up);
  const double dw_len = (a_fwd * da_fwd + f_up * df_up) / w_len;
  const double roll = std::atan2(-a_lat, w_len);
  const double droll = atan2Rate(-a_lat, -da_lat, w_len, dw_len);

  const double phi = roll + vib(3, 0), theta = pitch + vib(4, 0), yaw_total = psi + vib(5, 0);
  const double dphi = droll + vib(3, 1), dtheta = dpitch + vib(4, 1), dyaw = dpsi + vib(5, 1);
  out.q_w_b = Quat(Eigen::AngleAxisd(yaw_total, Vec3::UnitZ()) *
                   Eigen::AngleAxisd(theta, Vec3::UnitY()) * Eigen::AngleAxisd(phi, Vec3::UnitX()));
  const double sphi = std::sin(phi), cphi = std::cos(phi);
  const double sth = std::sin(theta), cth = std::cos(theta);
  // Body rates of ZYX Euler angles.
  out.w_b_radps = Vec3(dphi - dyaw * sth, dtheta * cphi + dyaw * cth * sphi,
                       -dtheta * sphi + dyaw * cth * cphi);
  return out;
}

}  // namespace hvio::sim
