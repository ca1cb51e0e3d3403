// A static start (configs/sim/static_start.yaml, its first 4 s: standing still on a take-off stand
// with the cameras 1.1 m above the asphalt): the PnP initializer fed with every frame starts at
// once, as VINS-Fusion does, and the zero-velocity detector holds the position while at rest,
// before initialization (the paper's height rule keeps it IMU-only) and after it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "estimator/run.h"
#include "eval/trajectory.h"
#include "sim_dataset.h"
#include "test_utils.h"

namespace hvio::estimator {
namespace {

const std::vector<std::string> kStaticStart = {"estimator.init.start_height_m=0",
                                               "estimator.init.window_fill=every_frame"};
const std::string kZupt = "estimator.zero_velocity.enabled=true";

struct Outcome {
  YAML::Node run_json;
  double init_s = -1.0;     // time of initialization from the start; -1: never
  double drift_m = 0.0;     // largest distance of a trajectory row from the first one
  double still_frames = 0;  // run.json counts.still_frames
};

class StaticStart : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = std::make_unique<test::TempDir>();
    test::simulateDataset("configs/sim/static_start.yaml", {"duration_s=4"}, *tmp_ / "still");
  }
  static void TearDownTestSuite() { tmp_.reset(); }

  static const Outcome& outcome(const std::string& config, std::vector<std::string> overrides) {
    std::string key = config;
    for (const std::string& o : overrides) key += " " + o;
    auto found = outcomes_.find(key);
    if (found != outcomes_.end()) return found->second;
    const std::string run_dir = *tmp_ / ("run" + std::to_string(outcomes_.size()));
    runEstimator({*tmp_ / "still", config, overrides, run_dir});
    Outcome out;
    out.run_json = YAML::LoadFile(run_dir + "/run.json");
    const YAML::Node init = out.run_json["init"];
    const int64_t t0_ns = out.run_json["phases"][0]["t_start_ns"].as<int64_t>();
    if (init["success"].as<bool>()) {
      out.init_s = 1e-9 * static_cast<double>(init["t_ns"].as<int64_t>() - t0_ns);
    }
    const eval::Trajectory trajectory =
        eval::readTrajectoryFile(run_dir + "/trajectory.csv").trajectory;
    for (const Vec3& p : trajectory.p_w_b) {
      out.drift_m = std::max(out.drift_m, (p - trajectory.p_w_b.front()).norm());
    }
    out.still_frames = out.run_json["counts"]["still_frames"].as<double>();
    std::printf("%-80s init %.2f s  drift at rest %.4f m  still %.0f\n", key.c_str(), out.init_s,
                out.drift_m, out.still_frames);
    return outcomes_.emplace(key, std::move(out)).first->second;
  }

  static std::unique_ptr<test::TempDir> tmp_;
  static std::map<std::string, Outcome> outcomes_;
};

std::unique_ptr<test::TempDir> StaticStart::tmp_;
std::map<std::string, Outcome> StaticStart::outcomes_;

std::vector<std::string> with(std::vector<std::string> overrides, const std::string& more) {
  overrides.push_back(more);
  return overrides;
}

// 80 frames at rest; the first 0.25 s have no IMU window yet. The targets: initialized
// within 1 s of the start, under 5 mm of drift while at rest.
TEST_F(StaticStart, PnpInitializesAtOnceAndHoldsStill) {
  const Outcome& zupt = outcome("configs/baseline.yaml", with(kStaticStart, kZupt));
  EXPECT_GE(zupt.init_s, 0.4);  // ten frames at 20 Hz
  EXPECT_LT(zupt.init_s, 1.0);
  EXPECT_EQ(zupt.run_json["init"]["window_fill"].as<std::string>(), "every_frame");
  EXPECT_GT(zupt.still_frames, 60);
  EXPECT_LT(zupt.drift_m, 0.005);
  // Without the detector the window still initializes at once, and drifts more at rest.
  const Outcome& plain = outcome("configs/baseline.yaml", kStaticStart);
  EXPECT_LT(plain.init_s, 1.0);
  EXPECT_EQ(plain.still_frames, 0);
  EXPECT_GT(plain.drift_m, zupt.drift_m);
}

// The homography keeps the paper's height rule: it waits IMU-only (run.json says for what), and
// the detector holds the dead reckoning still, which alone drifts centimetres in 4 s.
TEST_F(StaticStart, ThePaperWaitsForItsHeightAndHoldsStill) {
  const Outcome& zupt = outcome("configs/paper.yaml", {kZupt});
  EXPECT_FALSE(zupt.run_json["init"]["success"].as<bool>());
  EXPECT_EQ(zupt.run_json["init"]["start_height_m"].as<double>(), 1.0);
  EXPECT_EQ(zupt.run_json["init"]["window_fill"].as<std::string>(), "keyframes");
  EXPECT_LT(zupt.drift_m, 0.005);
  const Outcome& plain = outcome("configs/paper.yaml", {});
  EXPECT_GT(plain.drift_m, 0.01);
}

}  // namespace
}  // namespace hvio::estimator
