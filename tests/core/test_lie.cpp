#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "core/lie.h"

namespace hvio {
namespace {

Vec3 randomVec3(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return scale * Vec3(u(rng), u(rng), u(rng));
}

TEST(SO3, ExpLogRoundTrip) {
  std::mt19937 rng(7);
  for (double scale : {1e-9, 1e-4, 0.5, 1.5}) {
    for (int i = 0; i < 50; ++i) {
      const Vec3 phi = randomVec3(rng, scale);
      EXPECT_LT((logSO3(expSO3(phi)) - phi).norm(), 1e-12 + 1e-10 * phi.norm());
    }
  }
}

TEST(SO3, LogNearPi) {
  const Vec3 axis = Vec3(1.0, 2.0, -0.5).normalized();
  const Vec3 phi = (M_PI - 1e-6) * axis;
  EXPECT_LT((logSO3(expSO3(phi)) - phi).norm(), 1e-8);
}

TEST(SO3, ExpMatchesAngleAxis) {
  const Vec3 phi(0.3, -0.2, 0.9);
  const Mat3 expected = Eigen::AngleAxisd(phi.norm(), phi.normalized()).toRotationMatrix();
  EXPECT_LT((expSO3(phi) - expected).norm(), 1e-14);
}

TEST(SO3, HatIsCrossProduct) {
  const Vec3 a(1.0, -2.0, 0.5);
  const Vec3 b(0.3, 0.7, -1.1);
  EXPECT_LT((hat(a) * b - a.cross(b)).norm(), 1e-15);
}

TEST(SO3, RightJacobianFirstOrder) {
  std::mt19937 rng(11);
  for (int i = 0; i < 20; ++i) {
    const Vec3 phi = randomVec3(rng, 1.0);
    const Vec3 dphi = randomVec3(rng, 1e-6);
    const Mat3 lhs = expSO3(phi + dphi);
    const Mat3 rhs = expSO3(phi) * expSO3(rightJacobianSO3(phi) * dphi);
    EXPECT_LT((lhs - rhs).norm(), 1e-11);
    EXPECT_LT((rightJacobianSO3(phi) * rightJacobianInvSO3(phi) - Mat3::Identity()).norm(), 1e-12);
  }
}

TEST(SE3, ExpLogRoundTrip) {
  std::mt19937 rng(3);
  for (int i = 0; i < 50; ++i) {
    Vec6 xi;
    xi << randomVec3(rng, 5.0), randomVec3(rng, 1.2);
    EXPECT_LT((SE3::exp(xi).log() - xi).norm(), 1e-10);
  }
}

TEST(SE3, ComposeInverseAndMatrix) {
  const SE3 T_a_b(expQuat(Vec3(0.1, 0.2, -0.3)), Vec3(1.0, 2.0, 3.0));
  const SE3 T_b_c(expQuat(Vec3(-0.4, 0.0, 0.2)), Vec3(-0.5, 0.1, 0.0));
  const Vec3 p_c(0.3, -0.7, 2.0);
  EXPECT_LT(((T_a_b * T_b_c) * p_c - T_a_b * (T_b_c * p_c)).norm(), 1e-14);
  EXPECT_LT(((T_a_b.inverse() * T_a_b).matrix() - Mat4::Identity()).norm(), 1e-14);
  EXPECT_LT(((T_a_b * T_b_c).matrix() - T_a_b.matrix() * T_b_c.matrix()).norm(), 1e-14);
  EXPECT_LT((SE3(T_a_b.matrix()).matrix() - T_a_b.matrix()).norm(), 1e-14);
}

}  // namespace
}  // namespace hvio
