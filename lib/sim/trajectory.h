// Smooth ground-truth trajectories of the rig. Position and yaw are per-axis septic Hermite
// segments through waypoints (C3: continuous jerk), roll and pitch follow the thrust
// direction a multicopter needs for that acceleration, and rotor vibration is a sum of
// sinusoids. Every derivative is analytic, so the IMU model never differentiates numerically.
#pragma once

#include <cstdint>
#include <vector>

#include "core/types.h"

namespace hvio::sim {

struct Waypoint {
  double t_s = 0.0;
  Vec3 p_w_b = Vec3::Zero();  // body (IMU) position
  double yaw_rad = 0.0;       // heading of the body x axis from east, counter-clockwise
};

struct VibrationParams {
  double amplitude_m = 1.0e-5;    // per axis and frequency: 0.6-1.5 m/s^2 at 38-61 Hz
  double amplitude_rad = 2.0e-4;  // per Euler angle and frequency; 38 Hz -> ~0.05 rad/s
  std::vector<double> frequencies_hz = {38.0, 47.0, 61.0};
  double spinup_s = 1.0;  // vibration starts this long before lift-off (motors spin up)
  double ramp_s = 0.5;    // and reaches full amplitude after this
};

// The truth at one instant: body pose, velocity, acceleration and body angular rate.
struct TrajectoryPoint {
  Vec3 p_w_b = Vec3::Zero();
  Vec3 v_w_b = Vec3::Zero();
  Vec3 a_w_b = Vec3::Zero();
  Quat q_w_b = Quat::Identity();
  Vec3 w_b_radps = Vec3::Zero();  // angular rate of the body in the body frame

  // What an ideal IMU at the body origin measures: R_w_b^T (a - g), g = (0, 0, -gravity).
  Vec3 specificForce(double gravity_mps2) const;
};

class Trajectory {
 public:
  // waypoints: at least two, strictly increasing times. A waypoint repeating its neighbour's
  // value on an axis, or an extremum of that axis, has zero velocity on it; elsewhere the
  // velocity is the central difference of the neighbours (Catmull-Rom). gravity_mps2: the
  // world's gravity, which the thrust (and so the tilt) counters. seed sets the vibration
  // phases. Throws std::invalid_argument on bad waypoints.
  Trajectory(std::vector<Waypoint> waypoints, const VibrationParams& vibration, double gravity_mps2,
             uint64_t seed);

  // t_s from the start of the trajectory; beyond the last waypoint the rig holds it.
  TrajectoryPoint evaluate(double t_s) const;

  double gravityMps2() const { return gravity_mps2_; }
  double endTime() const { return waypoints_.back().t_s; }
  // First instant the rig leaves its initial waypoint.
  double liftOffTime() const { return lift_off_s_; }

 private:
  struct Channel {
    std::vector<double> value;
    std::vector<double> rate;
  };
  // Value and first three time derivatives of one channel.
  Vec4 evalChannel(const Channel& channel, double t_s) const;

  std::vector<Waypoint> waypoints_;
  Channel channels_[4];  // east, north, up, yaw
  VibrationParams vibration_;
  double gravity_mps2_ = 0.0;
  std::vector<double> phases_;  // per (axis, frequency): 3 position + 3 angle axes
  double lift_off_s_ = 0.0;
};

}  // namespace hvio::sim
