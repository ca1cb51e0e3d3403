// estimator.init.* keys: defaults equal to configs/sim_downward.yaml, every bad value rejected
// naming its key.
#include <gtest/gtest.h>

#include "init/init_params.h"
#include "test_utils.h"

namespace hvio::init {
namespace {

InitParams load(const std::string& yaml) {
  return loadInitParams(Config::fromString(yaml, "test.yaml").section("estimator.init"));
}

TEST(InitParams, DefaultsAreTheDefaultConfigs) {
  const Config config = Config::fromFile("configs/sim_downward.yaml");
  const InitParams file = loadInitParams(config.section("estimator.init"));
  const InitParams code;
  EXPECT_EQ(file.method, code.method);
  EXPECT_EQ(file.start_height_m, code.start_height_m);
  EXPECT_EQ(file.min_features, code.min_features);
  EXPECT_EQ(file.min_pnp_points, code.min_pnp_points);
  EXPECT_EQ(file.homography_ransac_px, code.homography_ransac_px);
  EXPECT_EQ(file.pnp_ransac_px, code.pnp_ransac_px);
  EXPECT_EQ(file.max_scale_deviation, code.max_scale_deviation);
  EXPECT_EQ(file.scale_source, code.scale_source);
  EXPECT_EQ(file.min_plane_points, code.min_plane_points);
  EXPECT_EQ(file.gyro_bias, code.gyro_bias);
  EXPECT_EQ(file.visual_rotation_sigma_rad, code.visual_rotation_sigma_rad);
  EXPECT_EQ(file.homography_rotation, code.homography_rotation);
  EXPECT_EQ(file.fix_prior_normal, code.fix_prior_normal);
  // The paper as published by default.
  EXPECT_EQ(code.homography_rotation, HomographyRotation::kDecomposition);
  EXPECT_FALSE(code.fix_prior_normal);
  EXPECT_EQ(code.scale_source, ScaleSource::kEq8);
  EXPECT_EQ(code.gyro_bias, GyroBiasSource::kVisual);
  EXPECT_EQ(file.velocity_huber_px_per_s, code.velocity_huber_px_per_s);
  EXPECT_EQ(file.min_velocity_features, code.min_velocity_features);
  EXPECT_EQ(file.imu_scale_fallback, code.imu_scale_fallback);
  EXPECT_EQ(file.max_imu_scale_sigma, code.max_imu_scale_sigma);
  EXPECT_EQ(file.velocity_fusion, code.velocity_fusion);
  EXPECT_FALSE(code.imu_scale_fallback);
  EXPECT_EQ(code.velocity_fusion, VelocityFusion::kReplace);
  const InitParams p = load("estimator: {init: {method: pnp, homography_ransac_px: 2.5}}");
  EXPECT_EQ(p.method, InitMethod::kPnp);
  EXPECT_EQ(p.homography_ransac_px, 2.5);
  const InitParams g =
      load("estimator: {init: {homography_rotation: gyro, fix_prior_normal: true}}");
  EXPECT_EQ(g.homography_rotation, HomographyRotation::kGyro);
  EXPECT_TRUE(g.fix_prior_normal);
  const InitParams r = load("estimator: {init: {scale_source: plane, gyro_bias: fused}}");
  EXPECT_EQ(r.scale_source, ScaleSource::kPlane);
  EXPECT_EQ(r.gyro_bias, GyroBiasSource::kFused);
  EXPECT_EQ(load("estimator: {init: {gyro_bias: static}}").gyro_bias, GyroBiasSource::kStatic);
  const InitParams i = load(
      "estimator: {init: {scale_source: imu, max_imu_scale_sigma: 0.1, velocity_fusion: "
      "covariance}}");
  EXPECT_EQ(i.scale_source, ScaleSource::kImu);
  EXPECT_EQ(i.max_imu_scale_sigma, 0.1);
  EXPECT_EQ(i.velocity_fusion, VelocityFusion::kCovariance);
  EXPECT_TRUE(load("estimator: {init: {scale_source: plane, imu_scale_fallback: true}}")
                  .imu_scale_fallback);
}

TEST(InitParams, BadValuesNameTheKey) {
  for (const std::string key :
       {"start_height_m: -1", "min_features: 3", "min_pnp_points: 2", "homography_ransac_px: 0",
        "pnp_ransac_px: -2", "max_scale_deviation: 0", "velocity_huber_px_per_s: 0",
        "min_velocity_features: 1", "homography_rotation: imu", "fix_prior_normal: 3",
        "fix_prior_normal: true", "scale_source: pnp", "min_plane_points: 0", "gyro_bias: imu",
        "visual_rotation_sigma_rad: 0", "max_imu_scale_sigma: 0", "velocity_fusion: kalman",
        "imu_scale_fallback: 1"}) {
    const std::string name = key.substr(0, key.find(':'));
    const InputError e = test::expectInputError([&] { load("estimator: {init: {" + key + "}}"); });
    EXPECT_NE(std::string(e.what()).find("estimator.init." + name), std::string::npos) << e.what();
  }
  // The IMU's scale as the fallback of itself is a mistake.
  const InputError e = test::expectInputError(
      [] { load("estimator: {init: {scale_source: imu, imu_scale_fallback: true}}"); });
  EXPECT_NE(std::string(e.what()).find("needs scale_source: eq8 or plane"), std::string::npos)
      << e.what();
}

}  // namespace
}  // namespace hvio::init
