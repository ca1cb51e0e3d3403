#include <gtest/gtest.h>

#include "core/camera.h"
#include "test_utils.h"

namespace hvio {
namespace {

struct CameraCase {
  const char* name;
  DistortionModel model;
  Vec4 distortion;
};

// EuRoC cam0 radtan coefficients and a typical Kalibr equidistant calibration.
const CameraCase kCases[] = {
    {"none", DistortionModel::kNone, Vec4::Zero()},
    {"radtan", DistortionModel::kRadTan, Vec4(-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05)},
    {"equidistant", DistortionModel::kEquidistant, Vec4(-0.0137, 0.0248, -0.0167, 0.0035)},
};

class CameraTest : public ::testing::TestWithParam<CameraCase> {
 protected:
  CameraModel camera() const {
    return CameraModel(752, 480, Vec4(458.654, 457.296, 367.215, 248.375), GetParam().model,
                       GetParam().distortion);
  }
};

TEST_P(CameraTest, ProjectUnprojectRoundTrip) {
  const CameraModel cam = camera();
  for (int v = 0; v < cam.height(); v += 40) {
    for (int u = 0; u < cam.width(); u += 40) {
      const Vec2 uv(u + 0.25, v + 0.75);
      const Vec3 p_c = 3.7 * cam.unproject(uv);
      Vec2 uv_back;
      ASSERT_TRUE(cam.project(p_c, &uv_back));
      EXPECT_LT((uv_back - uv).norm(), 1e-6) << "at pixel " << uv.transpose();
    }
  }
}

TEST_P(CameraTest, ProjectionJacobianMatchesNumeric) {
  const CameraModel cam = camera();
  const Vec3 points[] = {{0.1, -0.2, 2.0}, {-0.6, 0.3, 1.5}, {0.5, 0.4, 1.0}, {0.0, 0.0, 4.0}};
  for (const Vec3& p_c : points) {
    Vec2 uv;
    Mat23 J;
    ASSERT_TRUE(cam.project(p_c, &uv, &J));
    const Eigen::MatrixXd J_num = test::numericJacobian(
        [&](const Vec3& p) {
          Vec2 out;
          cam.project(p, &out);
          return out;
        },
        p_c);
    EXPECT_LT((J - J_num).norm() / J_num.norm(), 1e-6) << "at " << p_c.transpose();
  }
}

TEST_P(CameraTest, DistortionJacobianMatchesNumeric) {
  const CameraModel cam = camera();
  for (const Vec2& xy : {Vec2(0.3, -0.2), Vec2(-0.5, 0.4), Vec2(0.01, 0.02)}) {
    Mat2 J;
    cam.distort(xy, &J);
    const Eigen::MatrixXd J_num =
        test::numericJacobian([&](const Vec2& x) { return cam.distort(x); }, xy);
    EXPECT_LT((J - J_num).norm(), 1e-7) << "at " << xy.transpose();
  }
}

TEST_P(CameraTest, PointBehindCameraDoesNotProject) {
  Vec2 uv(-1.0, -1.0);
  EXPECT_FALSE(camera().project(Vec3(0.1, 0.1, -1.0), &uv));
  EXPECT_FALSE(camera().project(Vec3(0.1, 0.1, 0.0), &uv));
  EXPECT_EQ(uv, Vec2(-1.0, -1.0));
}

INSTANTIATE_TEST_SUITE_P(AllModels, CameraTest, ::testing::ValuesIn(kCases),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(CameraModel, ParsesDistortionNames) {
  EXPECT_EQ(parseDistortionModel("radial-tangential"), DistortionModel::kRadTan);
  EXPECT_EQ(parseDistortionModel("radtan"), DistortionModel::kRadTan);
  EXPECT_EQ(parseDistortionModel("equidistant"), DistortionModel::kEquidistant);
  EXPECT_EQ(parseDistortionModel("none"), DistortionModel::kNone);
  EXPECT_THROW(parseDistortionModel("fov"), std::invalid_argument);
}

TEST(CameraModel, RejectsBadIntrinsics) {
  EXPECT_THROW(CameraModel(0, 480, Vec4(400, 400, 320, 240), DistortionModel::kNone, Vec4::Zero()),
               std::invalid_argument);
  EXPECT_THROW(CameraModel(640, 480, Vec4(-1, 400, 320, 240), DistortionModel::kNone, Vec4::Zero()),
               std::invalid_argument);
}

}  // namespace
}  // namespace hvio
