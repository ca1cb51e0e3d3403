// The whole estimator on a simulated vertical take-off over the helipad (12 s: 3 s at rest, a
// slow rise to 0.8 m at 5 s, then a climb through the 1 m start height to 6 m at 9 s): the IMU-only
// phase, the initialization and the sliding-window VIO, for the paper system and the
// VINS-Fusion-like baseline, scored by the evaluator against the simulator's ground truth.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>

#include <yaml-cpp/yaml.h>

#include "estimator/run.h"
#include "eval/evaluate.h"
#include "io/asl_files.h"
#include "io/asl_reader.h"
#include "sim_dataset.h"
#include "test_utils.h"

namespace hvio::estimator {
namespace {

struct Outcome {
  YAML::Node run_json;
  eval::Metrics metrics;
};

class PipelineSim : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = std::make_unique<test::TempDir>();
    test::simulateDataset("configs/sim/vertical_takeoff.yaml", {"duration_s=12", "seed=5"},
                          dataset());
  }
  static void TearDownTestSuite() { tmp_.reset(); }

  static std::string dataset() { return *tmp_ / "vertical"; }

  // Runs `config` (with overrides) once and evaluates it (posyaw on the init window).
  static const Outcome& outcome(const std::string& config,
                                const std::vector<std::string>& overrides = {}) {
    std::string key = config;
    for (const std::string& o : overrides) key += " " + o;
    auto found = outcomes_.find(key);
    if (found != outcomes_.end()) return found->second;
    const std::string run_dir = *tmp_ / ("run" + std::to_string(outcomes_.size()));
    runEstimator({dataset(), config, overrides, run_dir});
    eval::EvalOptions options;
    options.dataset_dir = dataset();
    options.run_dir = run_dir;
    options.plots = false;
    Outcome out{YAML::LoadFile(run_dir + "/run.json"), eval::evaluateRun(options).metrics};
    std::printf("%-40s init %s  ATE %.3f m  final drift %.3f m\n", key.c_str(),
                out.run_json["init"]["success"].as<bool>() ? "yes" : "no ",
                out.metrics.long_term.ate_m.norm, out.metrics.long_term.final_drift_m);
    return outcomes_.emplace(key, std::move(out)).first->second;
  }

  static std::unique_ptr<test::TempDir> tmp_;
  static std::map<std::string, Outcome> outcomes_;
};

std::unique_ptr<test::TempDir> PipelineSim::tmp_;
std::map<std::string, Outcome> PipelineSim::outcomes_;

// The run.json contract of a run that initialized: no reset, three contiguous phases, the init
// window inside the initializing phase and ending when VIO starts.
void expectInitializedRun(const YAML::Node& run, const std::string& method) {
  EXPECT_EQ(run["counts"]["resets"].as<size_t>(), 0u);
  const YAML::Node init = run["init"];
  EXPECT_EQ(init["method"].as<std::string>(), method);
  ASSERT_TRUE(init["success"].as<bool>()) << init["last_failure"];
  const YAML::Node phases = run["phases"];
  ASSERT_EQ(phases.size(), 3u);
  EXPECT_EQ(phases[0]["name"].as<std::string>(), "imu_only");
  EXPECT_EQ(phases[1]["name"].as<std::string>(), "initializing");
  EXPECT_EQ(phases[2]["name"].as<std::string>(), "vio");
  for (size_t k = 1; k < 3; ++k) {
    EXPECT_EQ(phases[k]["t_start_ns"].as<int64_t>(), phases[k - 1]["t_end_ns"].as<int64_t>());
  }
  const int64_t window_start = init["window_t_start_ns"].as<int64_t>();
  const int64_t window_end = init["window_t_end_ns"].as<int64_t>();
  EXPECT_GE(window_start, phases[1]["t_start_ns"].as<int64_t>());
  EXPECT_LT(window_start, window_end);
  EXPECT_EQ(window_end, phases[2]["t_start_ns"].as<int64_t>());
  EXPECT_EQ(init["t_ns"].as<int64_t>(), window_end);
  // The body passes 1 m just after 5 s; the window is ten keyframes of a fast climb, so the
  // whole initialization is over within 3 s of it.
  const double t_vio_s = 1e-9 * static_cast<double>(phases[2]["t_start_ns"].as<int64_t>() -
                                                    phases[0]["t_start_ns"].as<int64_t>());
  EXPECT_GT(t_vio_s, 4.0);
  EXPECT_LT(t_vio_s, 8.0);
}

TEST_F(PipelineSim, PaperSystemInitializesWithTheHomography) {
  const Outcome& paper = outcome("configs/paper.yaml");
  expectInitializedRun(paper.run_json, "homography");
  const YAML::Node init = paper.run_json["init"];
  // One eq. 21 value per inlier of the window's homographies.
  EXPECT_GT(init["homography_inliers"].as<int>(), 0);
  EXPECT_EQ(init["homography_indicator"].size(), init["homography_inliers"].as<size_t>());
  // The scale is the first window camera's distance to the ground (eq. 8 with OpenCV's t / d).
  // The window starts after the body passes the 1 m start height, with the camera 8 cm below
  // it: 0.8-1.5 m. (With the albedo cache instead of the reference renderer,
  // tests/sim_dataset.h, the homography initializes 9 attempts later, higher: scale 2.42 m.)
  const double scale_m = init["scale"].as<double>();
  EXPECT_GT(scale_m, 0.8);
  EXPECT_LT(scale_m, 1.5);
  // And it is that camera's true height over the flat helipad (measured: 1.117 against
  // 1.131 m). Bound 10 %: twice the < 5 % scale error behind test_init_sim's position bounds.
  const Calibration calibration = AslDataset(dataset()).calibration();
  const int64_t t_window_ns = init["window_t_start_ns"].as<int64_t>();
  bool found = false;
  for (const NavState& s :
       readStateCsv(dataset() + "/mav0/state_groundtruth_estimate0/data.csv").states) {
    if (s.t_ns != t_window_ns) continue;
    found = true;
    const double height_m = (s.p_w_b + s.q_w_b * calibration.cam0.T_b_c.translation()).z();
    EXPECT_NEAR(scale_m / height_m, 1.0, 0.1) << scale_m << " m against " << height_m << " m";
    // The stereo points' plane distances measure the same height (the same 10 % bound).
    EXPECT_NEAR(init["scale_plane_m"].as<double>() / height_m, 1.0, 0.1);
  }
  EXPECT_TRUE(found) << "no ground truth at the window's start";
  EXPECT_EQ(init["scale_eq8_m"].as<double>(), scale_m);
  // The diagnostics of the window's nine keyframe pairs; the paper replaces the alignment's
  // gyro bias by the visual rotations'.
  ASSERT_EQ(init["pairs"].size(), 9u);
  int inliers = 0;
  for (const YAML::Node& pair : init["pairs"]) {
    inliers += pair["homography_inliers"].as<int>();
    EXPECT_GE(pair["normal_to_prior_deg"].as<double>(), 0.0);
    EXPECT_GE(pair["rotation_to_gyro_deg"].as<double>(), 0.0);
  }
  EXPECT_EQ(inliers, init["homography_inliers"].as<int>());
  EXPECT_EQ(init["bias_gyro_before_radps"].size(), 3u);
  EXPECT_NE(init["bias_gyro_radps"][0].as<double>(),
            init["bias_gyro_before_radps"][0].as<double>());
}

TEST_F(PipelineSim, PnpBaselineHasNoScale) {
  const YAML::Node init = outcome("configs/baseline.yaml").run_json["init"];
  EXPECT_TRUE(init["scale"].IsNull());
  EXPECT_TRUE(init["scale_eq8_m"].IsNull());
  EXPECT_TRUE(init["scale_plane_m"].IsNull());
  ASSERT_EQ(init["pairs"].size(), 9u);
  for (const YAML::Node& pair : init["pairs"]) {
    EXPECT_EQ(pair["homography_inliers"].as<int>(), 0);
    EXPECT_TRUE(pair["normal_to_prior_deg"].IsNull());
  }
}

TEST_F(PipelineSim, BaselineInitializesWithPnp) {
  expectInitializedRun(outcome("configs/baseline.yaml").run_json, "pnp");
}

// Stereo observes the position once initialized: the VIO error over the run must be well below
// the IMU-only dead reckoning's, whose error grows with the square of time (about 0.3 m 5 s
// after lift-off, measured in test_imu_sim). Half of it is a loose bound for any working VIO.
// Absolute bound: the init window's error (the initializers' tests allow 0.15-0.25 m relative
// position) plus a few percent drift over the ~5 m climb after it: 0.3 m.
TEST_F(PipelineSim, VioBeatsImuOnly) {
  const Outcome& imu_only = outcome("configs/paper.yaml", {"estimator.init.start_height_m=1000"});
  EXPECT_FALSE(imu_only.run_json["init"]["success"].as<bool>());
  ASSERT_EQ(imu_only.run_json["phases"].size(), 1u);
  for (const char* config : {"configs/paper.yaml", "configs/baseline.yaml"}) {
    EXPECT_LT(outcome(config).metrics.long_term.ate_m.norm,
              0.5 * imu_only.metrics.long_term.ate_m.norm)
        << config;
    EXPECT_LT(outcome(config).metrics.long_term.ate_m.norm, 0.3) << config;
  }
}

// The IMU ends at 9 s, during the VIO phase, while the images go on to 12 s: the run completes,
// every frame has a row, and the frames after the last IMU sample hold the last state (there is
// nothing to propagate with), counted in run.json.
TEST_F(PipelineSim, ImuEndingDuringVioHoldsTheLastState) {
  namespace fs = std::filesystem;
  const std::string cut = *tmp_ / "imu_cut";
  fs::copy(dataset(), cut, fs::copy_options::recursive);
  const std::string imu_csv = cut + "/mav0/imu0/data.csv";
  const std::string text = test::readText(imu_csv);
  std::ifstream in(imu_csv);
  std::string line;
  std::string kept;
  int64_t t_first_ns = -1;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') {
      kept += line + "\n";
      continue;
    }
    const int64_t t_ns = std::stoll(line.substr(0, line.find(',')));
    if (t_first_ns < 0) t_first_ns = t_ns;
    if (t_ns - t_first_ns <= 9'000'000'000) kept += line + "\n";
  }
  ASSERT_LT(kept.size(), text.size());
  test::writeText(imu_csv, kept);

  const std::string run_dir = *tmp_ / "run_imu_cut";
  const RunSummary summary = runEstimator({cut, "configs/paper.yaml", {}, run_dir});
  const YAML::Node run = YAML::LoadFile(run_dir + "/run.json");
  EXPECT_TRUE(run["init"]["success"].as<bool>());
  EXPECT_EQ(run["phases"].size(), 3u);
  const std::vector<NavState> rows = readStateCsv(run_dir + "/trajectory.csv").states;
  EXPECT_EQ(rows.size(), summary.frames);
  const size_t held = run["counts"]["frames_without_later_imu"].as<size_t>();
  // 3 s of frames at 20 Hz after the IMU's end.
  EXPECT_GE(held, 55u);
  ASSERT_LT(held, rows.size());
  for (size_t k = rows.size() - held; k < rows.size(); ++k) {
    EXPECT_EQ(rows[k].p_w_b, rows[rows.size() - held - 1].p_w_b) << k;
  }
}

}  // namespace
}  // namespace hvio::estimator
