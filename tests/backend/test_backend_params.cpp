// estimator.backend.* and estimator.pixel_deviation.* loading: defaults, overrides and every
// rejected value.
#include <gtest/gtest.h>

#include "backend/backend_params.h"
#include "backend/pixel_deviation_params.h"
#include "test_utils.h"

namespace hvio::backend {
namespace {

BackendParams load(const std::string& yaml) {
  const Config config = Config::fromString(yaml, "test.yaml");
  return loadBackendParams(config.section("estimator.backend"));
}

TEST(BackendParams, DefaultsAndOverrides) {
  const BackendParams d = load("");
  EXPECT_EQ(d.window_size, BackendParams().window_size);
  EXPECT_EQ(d.min_sigma_px, 0.5);
  const BackendParams p =
      load("estimator:\n  backend:\n    window_size: 6\n    max_sigma_px: 4.0\n");
  EXPECT_EQ(p.window_size, 6);
  EXPECT_EQ(p.max_sigma_px, 4.0);
}

TEST(BackendParams, BadValuesNameTheKey) {
  for (const std::string bad :
       {"window_size: 1", "max_iterations: 0", "huber_sigmas: 0", "min_track_frames: 1",
        "min_depth_m: 0", "max_depth_m: 0.05", "min_triangulation_angle_deg: 0", "min_sigma_px: 0",
        "max_sigma_px: 0.1", "outlier_px: -1", "feature_outlier_px: -1", "num_threads: 0",
        "window_size: ten"}) {
    const InputError e =
        test::expectInputError([&] { load("estimator:\n  backend:\n    " + bad + "\n"); });
    EXPECT_NE(std::string(e.what()).find(bad.substr(0, bad.find(':'))), std::string::npos)
        << e.what();
  }
}

PixelDeviationParams loadDeviation(const std::string& yaml) {
  const Config config = Config::fromString(yaml, "test.yaml");
  return loadPixelDeviationParams(config.section("estimator.pixel_deviation"));
}

TEST(PixelDeviationParams, ModesAndBadValuesNameTheKey) {
  EXPECT_EQ(loadDeviation("").mode, PixelDeviationMode::kDynamic);
  const PixelDeviationParams p = loadDeviation(
      "estimator:\n  pixel_deviation:\n    mode: predicted\n    tracker_px: 0.3\n"
      "    huber_px: 2.0\n");
  EXPECT_EQ(p.mode, PixelDeviationMode::kPredicted);
  EXPECT_EQ(p.tracker_px, 0.3);
  EXPECT_EQ(p.huber_px, 2.0);
  for (const std::string bad : {"mode: adaptive", "fixed_px: 0", "tracker_px: 0", "huber_px: -1"}) {
    const InputError e = test::expectInputError(
        [&] { loadDeviation("estimator:\n  pixel_deviation:\n    " + bad + "\n"); });
    EXPECT_NE(std::string(e.what()).find(bad.substr(0, bad.find(':'))), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace hvio::backend
