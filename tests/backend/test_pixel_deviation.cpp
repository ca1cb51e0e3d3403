// The paper's pixel deviations (III.F) on hand-computable geometry.
#include <gtest/gtest.h>

#include "backend/pixel_deviation.h"
#include "core/lie.h"

namespace hvio::backend {
namespace {

constexpr double kF = 450.0;     // focal length, px
constexpr double kB = 0.12;      // baseline, m
constexpr double kExact = 1e-9;  // only round-off remains in these closed forms

TEST(StereoPixelDeviation, RectifiedPairIsEquations15To17) {
  const SE3 T_c1_c0(Quat::Identity(), Vec3(-kB, 0, 0));  // right camera b_l to the right
  const Vec2 xy_left(0.1, 0.05);
  const double z = 4.0;
  // A measured right point with 1.2 px horizontal disparity error and 0.8 px vertical disparity.
  const Vec2 xy_right(0.1 - kB / z + 1.2 / kF, 0.05 + 0.8 / kF);
  const auto t = triangulateStereo(xy_left, xy_right, T_c1_c0, kF);
  ASSERT_TRUE(t);
  // Eq. 15: z = f b / (u_L - u_R) with the measured horizontal disparity.
  const double disparity_px = kF * (xy_left.x() - xy_right.x());
  EXPECT_NEAR(t->depth_m, kF * kB / disparity_px, kExact);
  // Eq. 16-17: the re-projection has the measured u_R, so only the vertical disparity remains.
  EXPECT_NEAR(t->sigma_px, 0.8, kExact);
}

TEST(StereoPixelDeviation, UnrectifiedPairRecoversTheDepthOfAnExactMatch) {
  const SE3 T_c1_c0(expQuat(Vec3(0.01, -0.02, 0.015)), Vec3(-kB, 0.003, 0.002));
  const Vec2 xy_left(-0.2, 0.1);
  const double z = 2.5;
  const Vec3 p_c1 = T_c1_c0 * (z * Vec3(xy_left.x(), xy_left.y(), 1.0));
  const auto exact = triangulateStereo(xy_left, p_c1.head<2>() / p_c1.z(), T_c1_c0, kF);
  ASSERT_TRUE(exact);
  EXPECT_NEAR(exact->depth_m, z, 1e-9);
  EXPECT_NEAR(exact->sigma_px, 0.0, kExact);
  // Moved perpendicular to the epipolar line by 1 px: the deviation is that pixel.
  const Vec3 line =
      (T_c1_c0.rotation() * Vec3(xy_left.x(), xy_left.y(), 1.0)).cross(T_c1_c0.translation());
  const Vec2 normal = line.head<2>().normalized();
  const auto moved =
      triangulateStereo(xy_left, p_c1.head<2>() / p_c1.z() + normal / kF, T_c1_c0, kF);
  ASSERT_TRUE(moved);
  EXPECT_NEAR(moved->sigma_px, 1.0, 1e-6);
  // Rays that meet behind the cameras (negative disparity) give no triangulation.
  EXPECT_FALSE(triangulateStereo(xy_left, Vec2(xy_left.x() + 0.05, xy_left.y()),
                                 SE3(Quat::Identity(), Vec3(-kB, 0, 0)), kF));
}

TEST(MotionFieldPixelDeviation, ZeroForExactConstantVelocityAndTheHandValueWhenPerturbed) {
  // Translation parallel to the image plane at constant velocity, no rotation: the normalized
  // coordinates move exactly linearly, so eq. 19 is exact and eq. 20 gives 0.
  const Vec3 p_c(0.2, 0.1, 3.0);
  CameraMotion m;
  m.v_cam_c = Vec3(0.5, -0.3, 0.0);
  const double dt = 0.05;
  const Vec3 p_next = p_c - m.v_cam_c * dt;
  const Vec2 xy_next = p_next.head<2>() / p_next.z();
  EXPECT_NEAR(motionFieldSigmaPx(p_c, m, xy_next, dt, kF), 0.0, kExact);
  const Vec2 offset(0.001, -0.002);
  EXPECT_NEAR(motionFieldSigmaPx(p_c, m, xy_next + offset, dt, kF), kF * offset.norm(), kExact);
}

TEST(MotionFieldPixelDeviation, RotationAboutTheOpticalAxisAndTheLeverArm) {
  // Eq. 18 for a pure rotation w about z: v = -w x p; eq. 11 gives v_xy = (w y, -w x) / 1 at z=1.
  const Vec3 p_c(0.3, 0.2, 1.0);
  CameraMotion m;
  m.w_c = Vec3(0, 0, 0.4);
  const Vec3 v = motionFieldVelocity(p_c, m.v_cam_c, m.w_c);
  EXPECT_NEAR(v.x(), 0.4 * 0.2, kExact);
  EXPECT_NEAR(v.y(), -0.4 * 0.3, kExact);
  // Eq. 13: a body turning at 1 rad/s about up with the camera 0.1 m forward moves the camera
  // at 0.1 m/s sideways; the downward camera (180 deg about x) sees y and z flipped.
  const SE3 T_b_c(Quat(Eigen::AngleAxisd(EIGEN_PI, Vec3::UnitX())), Vec3(0.1, 0, 0));
  const CameraMotion c = cameraMotion(Quat::Identity(), Vec3(1, 0, 0), Vec3(0, 0, 1), T_b_c);
  EXPECT_LT((c.v_cam_c - Vec3(1, -0.1, 0)).norm(), kExact);
  EXPECT_LT((c.w_c - Vec3(0, 0, -1)).norm(), kExact);
}

}  // namespace
}  // namespace hvio::backend
