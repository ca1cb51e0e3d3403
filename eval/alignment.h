// Trajectory alignment: p_dst ~= s * R * p_src + t. Umeyama (1991) for se3/sim3, the same fit as
// evo's `evo_ape --align [--correct_scale]`; 4-DoF position + yaw for z-up worlds (posyaw, as
// rpg_trajectory_evaluation).
#pragma once

#include <string>
#include <vector>

#include "core/types.h"

namespace hvio::eval {

enum class AlignMethod { kPosYaw, kSe3, kSim3, kNone };
const char* toString(AlignMethod method);

struct Sim3 {
  double scale = 1.0;
  Mat3 R = Mat3::Identity();
  Vec3 t = Vec3::Zero();

  Vec3 operator*(const Vec3& p) const { return scale * (R * p) + t; }
};

// Least-squares similarity (with_scale) or rigid transform mapping src onto dst (Umeyama 1991,
// eqs. 34-42). Needs at least 3 pairs; throws std::invalid_argument otherwise.
Sim3 umeyama(const std::vector<Vec3>& src, const std::vector<Vec3>& dst, bool with_scale);

// Least-squares rotation about z plus translation (scale 1) mapping src onto dst: the closed
// form of the 2-D Procrustes problem on the centred x-y components. Needs at least 1 pair.
Sim3 fitPosYaw(const std::vector<Vec3>& src, const std::vector<Vec3>& dst);

// Translation for a given rotation about z: t = mean(dst) - R_z(yaw) mean(src).
Sim3 fitTranslationForYaw(const std::vector<Vec3>& src, const std::vector<Vec3>& dst,
                          double yaw_rad);

// RMS horizontal (x-y) distance of points from their centroid: below a few decimetres the yaw of
// a position-only fit is mostly noise (a vertical take-off).
double horizontalSpread(const std::vector<Vec3>& points);

}  // namespace hvio::eval
