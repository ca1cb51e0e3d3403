// Every estimator config at configs/ root loads, uses only known keys, and selects what DESIGN
// §8 says.
#include <gtest/gtest.h>

#include "estimator/estimator_params.h"
#include "mutate.h"
#include "test_utils.h"

namespace hvio::estimator {
namespace {

using backend::PixelDeviationMode;
using init::InitMethod;

EstimatorParams load(const std::string& file, const std::vector<std::string>& overrides = {}) {
  const Config config = Config::fromFile("configs/" + file, overrides);
  const EstimatorParams p = loadEstimatorParams(config);
  config.checkAllKeysUsed();
  return p;
}

TEST(EstimatorConfigs, AllLoadWithKnownKeys) {
  struct Case {
    const char* file;
    InitMethod method;
    PixelDeviationMode mode;
  };
  for (const Case& c :
       {Case{"sim_downward.yaml", InitMethod::kHomography, PixelDeviationMode::kDynamic},
        Case{"euroc.yaml", InitMethod::kPnp, PixelDeviationMode::kDynamic},
        Case{"paper.yaml", InitMethod::kHomography, PixelDeviationMode::kDynamic},
        Case{"paper_refined.yaml", InitMethod::kHomography, PixelDeviationMode::kPredicted},
        Case{"baseline.yaml", InitMethod::kPnp, PixelDeviationMode::kFixed},
        Case{"baseline_static_start.yaml", InitMethod::kPnp, PixelDeviationMode::kFixed},
        Case{"homography_fixed.yaml", InitMethod::kHomography, PixelDeviationMode::kFixed},
        Case{"pnp_dynamic.yaml", InitMethod::kPnp, PixelDeviationMode::kDynamic},
        Case{"pnp_predicted.yaml", InitMethod::kPnp, PixelDeviationMode::kPredicted}}) {
    const EstimatorParams p = load(c.file);
    EXPECT_EQ(p.init.method, c.method) << c.file;
    EXPECT_EQ(p.pixel_deviation.mode, c.mode) << c.file;
    EXPECT_EQ(p.pixel_deviation.fixed_px, 1.5) << c.file;
  }
}

// The paper as published, and paper_refined: the paper plus hvio's corrections (DESIGN §8).
TEST(EstimatorConfigs, PaperRefinedIsThePaperWithTheCorrections) {
  const EstimatorParams paper = load("paper.yaml");
  const EstimatorParams refined = load("paper_refined.yaml");
  EXPECT_EQ(paper.init.homography_rotation, init::HomographyRotation::kDecomposition);
  EXPECT_EQ(refined.init.homography_rotation, init::HomographyRotation::kGyro);
  EXPECT_FALSE(refined.init.fix_prior_normal);
  EXPECT_EQ(refined.init.start_height_m, paper.init.start_height_m);
  EXPECT_EQ(paper.pixel_deviation.mode, PixelDeviationMode::kDynamic);
  EXPECT_EQ(refined.pixel_deviation.mode, PixelDeviationMode::kPredicted);
  EXPECT_EQ(refined.backend.min_sigma_px, paper.backend.min_sigma_px);
  EXPECT_EQ(paper.init.scale_source, init::ScaleSource::kEq8);
  EXPECT_EQ(refined.init.scale_source, init::ScaleSource::kPlane);
  EXPECT_EQ(refined.init.gyro_bias, paper.init.gyro_bias);
  EXPECT_FALSE(paper.frontend.stereo_equalize_gain);
  EXPECT_TRUE(refined.frontend.stereo_equalize_gain);
  EXPECT_EQ(refined.frontend.stereo_seed, paper.frontend.stereo_seed);
  // The baseline stays VINS-Fusion's: none of the corrections.
  const EstimatorParams baseline = load("baseline.yaml");
  EXPECT_EQ(baseline.init.gyro_bias, init::GyroBiasSource::kVisual);
  EXPECT_FALSE(baseline.frontend.stereo_equalize_gain);
}

// The static starts: the baseline's variant and EuRoC's start at once on every frame and hold
// still frames; the simulated rig's configs keep the height rule and no detector.
TEST(EstimatorConfigs, StaticStartConfigs) {
  for (const char* file : {"baseline_static_start.yaml", "euroc.yaml"}) {
    const EstimatorParams p = load(file);
    EXPECT_EQ(p.init.start_height_m, 0.0) << file;
    EXPECT_EQ(p.init.window_fill, init::WindowFill::kEveryFrame) << file;
    EXPECT_TRUE(p.zero_velocity.enabled) << file;
  }
  const EstimatorParams baseline = load("baseline.yaml");
  EXPECT_EQ(baseline.init.start_height_m, 1.0);
  EXPECT_EQ(baseline.init.window_fill, init::WindowFill::kKeyframes);
  EXPECT_FALSE(baseline.zero_velocity.enabled);
}

TEST(EstimatorConfigs, TheDefaultConfigListsTheDefaults) {
  EXPECT_EQ(load("sim_downward.yaml").frontend.max_features,
            frontend::FrontendParams().max_features);
  const Config empty = Config::fromString("", "empty.yaml");
  const EstimatorParams d = loadEstimatorParams(empty);
  const EstimatorParams s = load("sim_downward.yaml");
  EXPECT_EQ(d.frontend.min_distance_px, s.frontend.min_distance_px);
  EXPECT_EQ(d.imu.static_duration_s, s.imu.static_duration_s);
  EXPECT_EQ(d.init.start_height_m, s.init.start_height_m);
  EXPECT_EQ(d.init.window_fill, s.init.window_fill);
  EXPECT_EQ(d.zero_velocity.enabled, s.zero_velocity.enabled);
  EXPECT_EQ(d.zero_velocity.window_s, s.zero_velocity.window_s);
  EXPECT_EQ(d.zero_velocity.max_flow_px_per_s, s.zero_velocity.max_flow_px_per_s);
  EXPECT_EQ(d.zero_velocity.min_tracks, s.zero_velocity.min_tracks);
  EXPECT_EQ(d.zero_velocity.sigma_mps, s.zero_velocity.sigma_mps);
  EXPECT_EQ(d.zero_velocity.position_sigma_m, s.zero_velocity.position_sigma_m);
}

TEST(EstimatorConfigs, OverridesAndBadValues) {
  EXPECT_EQ(load("paper.yaml", {"estimator.pixel_deviation.mode=fixed"}).pixel_deviation.mode,
            PixelDeviationMode::kFixed);
  EXPECT_EQ(
      load("baseline.yaml", {"estimator.pixel_deviation.fixed_px=2.5"}).pixel_deviation.fixed_px,
      2.5);
  for (const char* bad :
       {"estimator.pixel_deviation.fixed_px=0", "estimator.pixel_deviation.mode=sometimes",
        "estimator.init.method=vins", "estimator.init.min_features=-1",
        "estimator.imu.static_duration_s=0", "estimator.frontend.max_features=0",
        "estimator.init.window_fill=sometimes", "estimator.zero_velocity.window_s=0"}) {
    EXPECT_FALSE(test::expectInputError([&] { load("paper.yaml", {bad}); }).field().empty()) << bad;
  }
  const InputError unknown =
      test::expectInputError([&] { load("paper.yaml", {"estimator.init.windw=3"}); });
  EXPECT_EQ(unknown.field(), "estimator.init.windw");
}

// A damaged config (tests/mutate.h) loads or is rejected with an InputError naming a file: a
// YAML syntax error, a wrong type, a bad enum value, a value out of range or an unknown key.
TEST(EstimatorConfigs, DamagedConfigLoadsOrIsRejected) {
  const test::TempDir tmp;
  const std::string path = tmp / "sim_downward.yaml";
  test::writeText(path, test::readText("configs/sim_downward.yaml"));
  const test::MutationOutcome outcome = test::mutateAndConsume(path, 7, 300, [&] {
    const Config config = Config::fromFile(path);
    loadEstimatorParams(config);
    config.checkAllKeysUsed();
  });
  // Most edits land in comments (half the file): those load.
  EXPECT_GT(outcome.rejected, 0);
  EXPECT_GT(outcome.read, 0);
}

}  // namespace
}  // namespace hvio::estimator
