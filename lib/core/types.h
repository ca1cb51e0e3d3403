// Fixed-size Eigen types used across hvio. Quaternions are Hamilton (Eigen's convention):
// q_a_b rotates b-coordinates into a-coordinates, p_a = q_a_b * p_b. Files store them as
// w, x, y, z (EuRoC/ASL) or x, y, z, w (TUM); the reader and writer convert.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace hvio {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Vec9 = Eigen::Matrix<double, 9, 1>;
using Vec15 = Eigen::Matrix<double, 15, 1>;
using Mat2 = Eigen::Matrix2d;
using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Mat9 = Eigen::Matrix<double, 9, 9>;
using Mat15 = Eigen::Matrix<double, 15, 15>;
using Mat23 = Eigen::Matrix<double, 2, 3>;
using Quat = Eigen::Quaterniond;

}  // namespace hvio
