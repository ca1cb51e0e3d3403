// Failure detection and recovery of the whole estimator on a simulated oblique take-off over
// asphalt (12 s, texture 256: 3 s at rest, then a straight climb at ~1.4 m/s to the end). A copy
// of the dataset has black stereo images from 7.5 s to 9 s: the back end loses its features.
// With a reset on lost features (estimator.failure.lost_frames = 10; the default 0 rides the
// loss out on the IMU factors) the pipeline must reset, dead-reckon through the rest of the
// blackout, re-initialize once the images return and end in VIO with a bounded error. The
// untouched dataset must never trigger a reset. (The helipad gives too few stereo matches at the
// blackout's height to re-initialize.)
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>
#include <opencv2/imgcodecs.hpp>

#include "core/time.h"
#include "estimator/run.h"
#include "eval/evaluate.h"
#include "io/asl_files.h"
#include "sim_dataset.h"
#include "test_utils.h"

namespace hvio::estimator {
namespace {

namespace fs = std::filesystem;

constexpr double kBlackStartS = 7.5;
constexpr double kBlackEndS = 9.0;

struct ErrorRow {
  int64_t t_ns = 0;
  double e_norm_m = 0.0;
  double e_roll_deg = 0.0;
  double e_pitch_deg = 0.0;
};

struct Outcome {
  YAML::Node run_json;
  eval::Metrics metrics;
  std::vector<ErrorRow> errors;  // eval's errors.csv: aligned on the (first) init window
  std::vector<NavState> trajectory;
};

// eval's errors.csv (columns: t, timestamp, in_init_window, p_ref xyz, p_est xyz, e xyz, e_norm,
// e_v xyz, e_roll, e_pitch, e_yaw).
std::vector<ErrorRow> readErrors(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::vector<ErrorRow> rows;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream cells(line);
    std::vector<std::string> c;
    for (std::string cell; std::getline(cells, cell, ',');) c.push_back(cell);
    rows.push_back(
        {std::stoll(c.at(1)), std::stod(c.at(12)), std::stod(c.at(16)), std::stod(c.at(17))});
  }
  return rows;
}

// RMS of |value(row)| over the rows with t_start_ns <= t < t_end_ns.
template <typename Fn>
double rms(const std::vector<ErrorRow>& rows, int64_t t_start_ns, int64_t t_end_ns, Fn value) {
  double sum = 0.0;
  size_t n = 0;
  for (const ErrorRow& r : rows) {
    if (r.t_ns < t_start_ns || r.t_ns >= t_end_ns) continue;
    sum += value(r) * value(r);
    ++n;
  }
  EXPECT_GT(n, 0u);
  return n > 0 ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
}

double rmse(const std::vector<ErrorRow>& rows, int64_t t_start_ns, int64_t t_end_ns) {
  return rms(rows, t_start_ns, t_end_ns, [](const ErrorRow& r) { return r.e_norm_m; });
}

// Roll and pitch together: sqrt(rms(roll)^2 + rms(pitch)^2).
double tiltRmse(const std::vector<ErrorRow>& rows, int64_t t_start_ns, int64_t t_end_ns) {
  return rms(rows, t_start_ns, t_end_ns,
             [](const ErrorRow& r) { return std::hypot(r.e_roll_deg, r.e_pitch_deg); });
}

int64_t ns(const YAML::Node& node) { return node.as<int64_t>(); }

// Simulates `scenario` into normal_dir and copies it to blackout_dir with both cameras black
// over [black_start_s, black_end_s); returns the first time stamp and the images blacked.
std::pair<int64_t, int> simulateWithBlackout(const std::string& scenario,
                                             const std::vector<std::string>& overrides,
                                             const std::string& normal_dir,
                                             const std::string& blackout_dir, double black_start_s,
                                             double black_end_s) {
  test::simulateDataset(scenario, overrides, normal_dir);
  fs::copy(normal_dir, blackout_dir, fs::copy_options::recursive);
  const int64_t t0_ns =
      readStateCsv(normal_dir + "/mav0/state_groundtruth_estimate0/data.csv").states.at(0).t_ns;
  int blacked = 0;
  for (const char* cam : {"cam0", "cam1"}) {
    for (const fs::directory_entry& e :
         fs::directory_iterator(blackout_dir + "/mav0/" + cam + "/data")) {
      const double t_s = nsToSeconds(std::stoll(e.path().stem().string()) - t0_ns);
      if (t_s < black_start_s || t_s >= black_end_s) continue;
      const cv::Mat image = cv::imread(e.path().string(), cv::IMREAD_GRAYSCALE);
      EXPECT_FALSE(image.empty()) << e.path();
      EXPECT_TRUE(cv::imwrite(e.path().string(), cv::Mat::zeros(image.size(), CV_8UC1)));
      ++blacked;
    }
  }
  return {t0_ns, blacked};
}

// Runs the estimator and evaluates the run (posyaw on the first init window).
Outcome runAndEvaluate(const std::string& dataset, const std::string& config,
                       const std::vector<std::string>& overrides, const std::string& run_dir) {
  runEstimator({dataset, config, overrides, run_dir});
  eval::EvalOptions options;
  options.dataset_dir = dataset;
  options.run_dir = run_dir;
  options.plots = false;
  const eval::EvalResult result = eval::evaluateRun(options);
  Outcome out{YAML::LoadFile(run_dir + "/run.json"), result.metrics, readErrors(result.errors_csv),
              readStateCsv(run_dir + "/trajectory.csv").states};
  std::printf("%-60s resets %zu  ATE %.3f m\n", (dataset + " " + config).c_str(),
              out.run_json["counts"]["resets"].as<size_t>(), out.metrics.long_term.ate_m.norm);
  return out;
}

class PipelineRecovery : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = std::make_unique<test::TempDir>();
    std::tie(t0_ns_, blacked_) =
        simulateWithBlackout("configs/sim/oblique_takeoff.yaml",
                             {"duration_s=12", "seed=7", "scene=asphalt", "scene_texture.size=256"},
                             normal(), blackout(), kBlackStartS, kBlackEndS);
  }
  static void TearDownTestSuite() { tmp_.reset(); }

  static std::string normal() { return *tmp_ / "normal"; }
  static std::string blackout() { return *tmp_ / "blackout"; }
  // The blackout run of `config` with a reset after 10 lost frames (0.5 s).
  static const Outcome& resetOnLoss(const std::string& config) {
    return outcome(blackout(), config, {"estimator.failure.lost_frames=10"});
  }

  static const Outcome& outcome(const std::string& dataset, const std::string& config,
                                const std::vector<std::string>& overrides = {}) {
    std::string key = dataset + " " + config;
    for (const std::string& o : overrides) key += " " + o;
    auto found = outcomes_.find(key);
    if (found != outcomes_.end()) return found->second;
    const std::string run_dir = *tmp_ / ("run" + std::to_string(outcomes_.size()));
    return outcomes_.emplace(key, runAndEvaluate(dataset, config, overrides, run_dir))
        .first->second;
  }

  static int64_t at(double t_s) { return t0_ns_ + secondsToNs(t_s); }

  static std::unique_ptr<test::TempDir> tmp_;
  static std::map<std::string, Outcome> outcomes_;
  static int64_t t0_ns_;
  static int blacked_;
};

std::unique_ptr<test::TempDir> PipelineRecovery::tmp_;
std::map<std::string, Outcome> PipelineRecovery::outcomes_;
int64_t PipelineRecovery::t0_ns_ = 0;
int PipelineRecovery::blacked_ = 0;

const char* const kConfigs[] = {"configs/paper.yaml", "configs/baseline.yaml"};

TEST_F(PipelineRecovery, NormalRunNeverResets) {
  for (const char* config : kConfigs) {
    const YAML::Node run = outcome(normal(), config).run_json;
    EXPECT_EQ(run["counts"]["resets"].as<size_t>(), 0u) << config;
    EXPECT_EQ(run["resets"].size(), 0u) << config;
    for (const auto& kv : run["counts"]["failures"]) {
      EXPECT_EQ(kv.second.as<size_t>(), 0u) << config << " " << kv.first.as<std::string>();
    }
    ASSERT_EQ(run["phases"].size(), 3u) << config;
    EXPECT_EQ(run["phases"][2]["name"].as<std::string>(), "vio") << config;
  }
}

TEST_F(PipelineRecovery, BlackImagesResetAndReinitialize) {
  // 1.5 s of both cameras at 20 Hz.
  ASSERT_EQ(blacked_, 60);
  for (const char* config : kConfigs) {
    SCOPED_TRACE(config);
    const YAML::Node run = resetOnLoss(config).run_json;
    ASSERT_EQ(run["counts"]["resets"].as<size_t>(), 1u);
    const YAML::Node reset = run["resets"][0];
    ASSERT_EQ(reset["reasons"].size(), 1u);
    EXPECT_EQ(reset["reasons"][0].as<std::string>(), "lost_features");
    EXPECT_EQ(run["counts"]["failures"]["lost_features"].as<int>(), 1);
    // The window (10 frames) empties of pre-blackout features within 0.5 s, then lost_frames
    // (10, 0.5 s) more: the reset comes inside the blackout.
    EXPECT_GT(ns(reset["t_ns"]), at(kBlackStartS));
    EXPECT_LT(ns(reset["t_ns"]), at(kBlackEndS));
    EXPECT_LT(ns(reset["last_good_t_ns"]), ns(reset["t_ns"]));

    // imu_only, initializing, vio, then initializing and vio again, contiguous.
    const YAML::Node phases = run["phases"];
    ASSERT_EQ(phases.size(), 5u);
    const char* names[] = {"imu_only", "initializing", "vio", "initializing", "vio"};
    for (size_t k = 0; k < 5; ++k) {
      EXPECT_EQ(phases[k]["name"].as<std::string>(), names[k]) << k;
      if (k > 0) {
        EXPECT_EQ(ns(phases[k]["t_start_ns"]), ns(phases[k - 1]["t_end_ns"])) << k;
      }
    }
    EXPECT_EQ(ns(phases[3]["t_start_ns"]), ns(reset["t_ns"]));

    // The first initialization stays in "init"; the new one starts after the images return.
    const YAML::Node init = run["init"];
    ASSERT_TRUE(init["success"].as<bool>());
    EXPECT_EQ(ns(init["t_ns"]), ns(phases[2]["t_start_ns"]));
    const YAML::Node reinit = reset["init"];
    ASSERT_TRUE(reinit["success"].as<bool>()) << reinit["last_failure"];
    // failure.reinit_method defaults to pnp, whatever init.method is.
    EXPECT_EQ(reinit["method"].as<std::string>(), "pnp");
    EXPECT_GE(ns(reinit["window_t_start_ns"]), at(kBlackEndS));
    EXPECT_EQ(ns(reinit["t_ns"]), ns(phases[4]["t_start_ns"]));
    EXPECT_EQ(ns(reinit["window_t_end_ns"]), ns(reinit["t_ns"]));
  }
}

// failure.reinit_method=same: the paper config re-initializes with its own homography. The
// climb goes on after the blackout (~1.4 m/s), so the homography has its translation.
TEST_F(PipelineRecovery, ReinitMethodSameUsesTheInitMethod) {
  const YAML::Node run =
      outcome(blackout(), "configs/paper.yaml",
              {"estimator.failure.lost_frames=10", "estimator.failure.reinit_method=same"})
          .run_json;
  EXPECT_EQ(run["init"]["method"].as<std::string>(), "homography");
  ASSERT_EQ(run["resets"].size(), 1u);
  const YAML::Node reinit = run["resets"][0]["init"];
  EXPECT_EQ(reinit["method"].as<std::string>(), "homography");
  ASSERT_TRUE(reinit["success"].as<bool>()) << reinit["last_failure"];
  EXPECT_GE(ns(reinit["window_t_start_ns"]), at(kBlackEndS));
  const YAML::Node phases = run["phases"];
  EXPECT_EQ(phases[phases.size() - 1]["name"].as<std::string>(), "vio");
}

// hvio eval scores the init window of the first initialization, not the re-initialization.
TEST_F(PipelineRecovery, EvalUsesTheFirstInitialization) {
  for (const char* config : kConfigs) {
    SCOPED_TRACE(config);
    const Outcome& out = resetOnLoss(config);
    const YAML::Node init = out.run_json["init"];
    ASSERT_TRUE(out.metrics.initialized.value_or(false));
    ASSERT_TRUE(out.metrics.init_time_s.has_value());
    EXPECT_NEAR(*out.metrics.init_time_s,
                nsToSeconds(ns(init["t_ns"]) - out.trajectory.front().t_ns), 1e-9);
    ASSERT_TRUE(out.metrics.init_window.has_value());
    EXPECT_NEAR(out.metrics.init_window->t_end_s,
                nsToSeconds(ns(init["window_t_end_ns"]) - out.trajectory.front().t_ns), 1e-9);
    // The first init is the same as without the blackout (before 7.5 s nothing differs).
    const YAML::Node normal_init = outcome(normal(), config).run_json["init"];
    EXPECT_EQ(ns(init["window_t_start_ns"]), ns(normal_init["window_t_start_ns"]));
    EXPECT_EQ(ns(init["window_t_end_ns"]), ns(normal_init["window_t_end_ns"]));
  }
}

// The measured errors (seed 7; RMS of the position error, eval aligned on the first init window;
// both configs re-initialize with PnP, failure.reinit_method's default):
//   config    after re-init (9.9-12 s)   normal run, same span   blackout (7.5-9.9 s) / normal
//   paper     0.263 m                    0.200 m                 0.191 / 0.131 m
//   baseline  0.103 m                    0.073 m                 0.081 / 0.049 m
// The re-initialized window is anchored at the dead-reckoned pose of its first frame (1.5 s of
// IMU-only propagation from the last good state, whose velocity error of a few cm/s grows into
// several cm), so the error after it is the normal run's plus that drift: 0.03-0.06 m measured.
// Bound: the normal run's error over the same span + 0.15 m, 2.5x the worst measured excess and
// below the ~0.3 m an IMU-only flight drifts in 5 s (test_imu_sim), so a re-initialization that
// does not work, or one anchored far from the last good state, fails it.
// Continuity: the reset frame is dead-reckoned from the frame before it, so its step equals the
// previous step up to the acceleration change over 50 ms (mm at ~1.4 m/s): 1 cm allows noise.
// Attitude (roll, pitch) from the reset to the end, measured 1.43 deg (paper; normal run 2.19)
// and 0.47 deg (baseline; 0.54): dead reckoning keeps the last good state's tilt (gyro drift
// over 1.5 s is hundredths of a degree), the re-initialization's own rotation error is 0.6-2.9
// deg (lib/init/README.md): bound the normal run's + 1 deg.
TEST_F(PipelineRecovery, ErrorAfterReinitializationIsBounded) {
  for (const char* config : kConfigs) {
    SCOPED_TRACE(config);
    const Outcome& out = resetOnLoss(config);
    const Outcome& normal_run = outcome(normal(), config);
    ASSERT_EQ(out.run_json["resets"].size(), 1u);
    const YAML::Node reset = out.run_json["resets"][0];
    const int64_t t_reinit_ns = ns(reset["init"]["t_ns"]);
    const int64_t t_end_ns = out.trajectory.back().t_ns + 1;
    const double after = rmse(out.errors, t_reinit_ns, t_end_ns);
    const double normal_after = rmse(normal_run.errors, t_reinit_ns, t_end_ns);
    std::printf(
        "%s: ATE after re-init at %.2f s: %.3f m (normal run %.3f m); 7.5 s to re-init: %.3f m "
        "(normal run %.3f m); tilt RMSE after the reset %.2f deg (normal run %.2f deg)\n",
        config, nsToSeconds(t_reinit_ns - t0_ns_), after, normal_after,
        rmse(out.errors, at(kBlackStartS), t_reinit_ns),
        rmse(normal_run.errors, at(kBlackStartS), t_reinit_ns),
        tiltRmse(out.errors, ns(reset["t_ns"]), t_end_ns),
        tiltRmse(normal_run.errors, ns(reset["t_ns"]), t_end_ns));
    EXPECT_LT(after, normal_after + 0.15);
    EXPECT_LT(tiltRmse(out.errors, ns(reset["t_ns"]), t_end_ns),
              tiltRmse(normal_run.errors, ns(reset["t_ns"]), t_end_ns) + 1.0);
    size_t k = 2;
    while (k < out.trajectory.size() && out.trajectory[k].t_ns != ns(reset["t_ns"])) ++k;
    ASSERT_LT(k, out.trajectory.size());
    const double step_m = (out.trajectory[k].p_w_b - out.trajectory[k - 1].p_w_b).norm();
    const double previous_step_m =
        (out.trajectory[k - 1].p_w_b - out.trajectory[k - 2].p_w_b).norm();
    EXPECT_NEAR(step_m, previous_step_m, 0.01);
  }
}

// The defaults (lost_frames 0) and estimator.failure.enabled=false: the same blackout never
// resets (the back end dead-reckons with its IMU factors until the features return).
TEST_F(PipelineRecovery, DefaultRidesTheBlackoutOut) {
  const YAML::Node run = outcome(blackout(), "configs/paper.yaml").run_json;
  EXPECT_EQ(run["counts"]["resets"].as<size_t>(), 0u);
  EXPECT_EQ(run["counts"]["failures"]["lost_features"].as<int>(), 0);
  EXPECT_EQ(run["phases"].size(), 3u);
}

TEST_F(PipelineRecovery, DisabledDetectionNeverResets) {
  const YAML::Node run =
      outcome(blackout(), "configs/paper.yaml", {"estimator.failure.enabled=false"}).run_json;
  EXPECT_EQ(run["counts"]["resets"].as<size_t>(), 0u);
  EXPECT_EQ(run["phases"].size(), 3u);
}

// A speed limit below the climb's ~1.4 m/s fails every VIO step: the pipeline must reset,
// re-initialize and fail again over and over, keeping the run.json record consistent (phases
// alternate and are contiguous, one reset per return to initializing, "init" the first
// initialization) and the trajectory continuous (a frame moves 7 cm at the climb's speed; a
// re-initialization anchored away from the dead-reckoned pose would jump by far more than the
// 0.2 m allowed).
TEST_F(PipelineRecovery, RepeatedFailuresKeepTheRecordConsistent) {
  const Outcome& out =
      outcome(normal(), "configs/paper.yaml", {"estimator.failure.max_speed_mps=0.5"});
  const YAML::Node run = out.run_json;
  const YAML::Node resets = run["resets"];
  ASSERT_GE(resets.size(), 2u);
  EXPECT_EQ(run["counts"]["resets"].as<size_t>(), resets.size());
  EXPECT_EQ(run["counts"]["failures"]["speed"].as<size_t>(), resets.size());
  const YAML::Node phases = run["phases"];
  EXPECT_EQ(phases[0]["name"].as<std::string>(), "imu_only");
  // imu_only, then initializing/vio pairs; the last re-initialization may still be collecting.
  ASSERT_GE(phases.size(), 1 + 2 * resets.size());
  ASSERT_LE(phases.size(), 3 + 2 * resets.size());
  for (size_t k = 1; k < phases.size(); ++k) {
    EXPECT_EQ(phases[k]["name"].as<std::string>(), k % 2 == 1 ? "initializing" : "vio") << k;
    EXPECT_EQ(ns(phases[k]["t_start_ns"]), ns(phases[k - 1]["t_end_ns"])) << k;
  }
  for (size_t r = 0; r < resets.size(); ++r) {
    EXPECT_EQ(ns(resets[r]["t_ns"]), ns(phases[3 + 2 * r]["t_start_ns"])) << r;
    bool speed = false;
    for (const auto& reason : resets[r]["reasons"]) speed |= reason.as<std::string>() == "speed";
    EXPECT_TRUE(speed) << r;
    if (r + 1 < resets.size()) {
      ASSERT_TRUE(resets[r]["init"]["success"].as<bool>()) << r;
      EXPECT_EQ(ns(resets[r]["init"]["t_ns"]), ns(phases[4 + 2 * r]["t_start_ns"])) << r;
    }
  }
  EXPECT_EQ(ns(run["init"]["t_ns"]),
            ns(outcome(normal(), "configs/paper.yaml").run_json["init"]["t_ns"]));
  EXPECT_EQ(out.trajectory.size(), run["counts"]["stereo_frames"].as<size_t>());
  for (size_t k = 1; k < out.trajectory.size(); ++k) {
    EXPECT_LT((out.trajectory[k].p_w_b - out.trajectory[k - 1].p_w_b).norm(), 0.2) << k;
  }
}

// A reset in a hover: the vertical take-off (hover at 6 m from 9 s) with both cameras black from
// 10 to 11 s and a reset after 10 lost frames. The rig makes no parallax, so no keyframes; the
// re-initialization must still fill its window (every 4th frame) and the PnP initializer needs
// no parallax. Before that rule the window never filled and the run dead-reckoned to its end.
// The paper config too: its re-initialization is PnP by default (failure.reinit_method), its
// homography would need a translation the hover does not make.
// Bound: the error over the last second, after the re-initialization, within 0.15 m of the run
// without the blackout (as ErrorAfterReinitializationIsBounded); dead reckoning from 10.5 s to
// the end would drift by more (~0.3 m in 5 s, test_imu_sim).
TEST(PipelineHoverRecovery, ReinitializesWhileHovering) {
  const test::TempDir tmp;
  const auto [t0_ns, blacked] =
      simulateWithBlackout("configs/sim/vertical_takeoff.yaml",
                           {"duration_s=14", "seed=7", "scene=asphalt", "scene_texture.size=256"},
                           tmp / "normal", tmp / "blackout", 10.0, 11.0);
  EXPECT_EQ(blacked, 40);
  const std::vector<std::string> reset_on_loss = {"estimator.failure.lost_frames=10"};
  for (const char* config : kConfigs) {
    SCOPED_TRACE(config);
    const std::string name = fs::path(config).stem();
    const Outcome normal_run =
        runAndEvaluate(tmp / "normal", config, reset_on_loss, tmp / ("normal_" + name));
    const Outcome out =
        runAndEvaluate(tmp / "blackout", config, reset_on_loss, tmp / ("black_" + name));
    EXPECT_EQ(normal_run.run_json["counts"]["resets"].as<size_t>(), 0u);
    ASSERT_EQ(out.run_json["resets"].size(), 1u);
    const YAML::Node reinit = out.run_json["resets"][0]["init"];
    EXPECT_EQ(reinit["method"].as<std::string>(), "pnp");
    ASSERT_TRUE(reinit["success"].as<bool>()) << reinit["last_failure"];
    const int64_t t_reinit_ns = ns(reinit["t_ns"]);
    const int64_t t_end_ns = out.trajectory.back().t_ns + 1;
    ASSERT_LT(t_reinit_ns, t_end_ns - secondsToNs(1.0));
    const YAML::Node phases = out.run_json["phases"];
    EXPECT_EQ(phases[phases.size() - 1]["name"].as<std::string>(), "vio");
    const double last_s = rmse(out.errors, t_end_ns - secondsToNs(1.0), t_end_ns);
    const double normal_last_s = rmse(normal_run.errors, t_end_ns - secondsToNs(1.0), t_end_ns);
    std::printf(
        "%s: re-initialized at %.2f s; error over the last second %.3f m (normal run %.3f m)\n",
        config, nsToSeconds(t_reinit_ns - t0_ns), last_s, normal_last_s);
    EXPECT_LT(last_s, normal_last_s + 0.15);
  }
  // The limitation failure.reinit_method=pnp avoids: the paper config re-initializing with its
  // homography fails every window in this hover (measured 7 attempts, "no homography
  // decomposition has every inlier in front of both cameras") and dead-reckons to the end.
  const Outcome same =
      runAndEvaluate(tmp / "blackout", "configs/paper.yaml",
                     {"estimator.failure.lost_frames=10", "estimator.failure.reinit_method=same"},
                     tmp / "black_paper_same");
  ASSERT_EQ(same.run_json["resets"].size(), 1u);
  const YAML::Node reinit = same.run_json["resets"][0]["init"];
  EXPECT_EQ(reinit["method"].as<std::string>(), "homography");
  EXPECT_FALSE(reinit["success"].as<bool>());
  EXPECT_GE(reinit["attempts"].as<int>(), 1);
  const YAML::Node phases = same.run_json["phases"];
  EXPECT_EQ(phases[phases.size() - 1]["name"].as<std::string>(), "initializing");
}

}  // namespace
}  // namespace hvio::estimator
