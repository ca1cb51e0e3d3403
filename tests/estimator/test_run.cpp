// `hvio run` end to end on a tiny generated dataset: every output file, the run.json contract,
// the IMU-only states, and every bad-input path (library and command line).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include <yaml-cpp/yaml.h>

#include "cli_runner.h"
#include "estimator/run.h"
#include "estimator/tiny_dataset.h"
#include "io/asl_files.h"
#include "io/csv.h"
#include "mutate.h"
#include "test_utils.h"

namespace hvio::estimator {
namespace {
namespace fs = std::filesystem;

class RunTest : public ::testing::Test {
 protected:
  void SetUp() override { info_ = test::writeTinyDataset(dataset(), 2.0); }

  std::string dataset() const { return tmp_ / "data"; }
  RunOptions options(const std::string& out, std::vector<std::string> overrides = {}) const {
    return {dataset(), "configs/sim_downward.yaml", std::move(overrides), tmp_ / out};
  }

  test::TempDir tmp_;
  test::TinyDataset info_;
};

TEST_F(RunTest, WritesEveryOutput) {
  size_t last_done = 0;
  size_t calls = 0;
  const RunSummary summary = runEstimator(options("run"), [&](size_t done, size_t total) {
    EXPECT_EQ(total, static_cast<size_t>(info_.frames));
    last_done = done;
    ++calls;
  });
  EXPECT_EQ(summary.frames, static_cast<size_t>(info_.frames));
  EXPECT_EQ(calls, summary.frames);
  EXPECT_EQ(last_done, summary.frames);
  EXPECT_GT(summary.real_time_factor, 0.0);

  const std::string run = tmp_ / "run";
  EXPECT_FALSE(test::hasSiblingLeftovers(run));
  const StateTrajectory csv = readStateCsv(run + "/trajectory.csv");
  const StateTrajectory tum = readTum(run + "/trajectory.tum");
  ASSERT_EQ(csv.states.size(), static_cast<size_t>(info_.frames));
  ASSERT_EQ(tum.states.size(), csv.states.size());
  for (size_t k = 0; k < csv.states.size(); ++k) {
    const NavState& s = csv.states[k];
    EXPECT_EQ(s.t_ns, test::TinyDataset::kT0Ns +
                          static_cast<int64_t>(k) * test::TinyDataset::kFramePeriodNs);
    // At rest with noise-free IMU: the aligned dead reckoning stays at the origin.
    EXPECT_LT(s.p_w_b.norm(), 1e-6) << k;
    EXPECT_LT(s.v_w_b.norm(), 1e-6) << k;
    EXPECT_EQ(tum.states[k].t_ns, s.t_ns);  // TUM keeps all 9 decimals of seconds
  }

  CsvReader features(run + "/features.csv");
  CsvRow row;
  int rows = 0;
  while (features.next(&row)) {
    row.expectAtLeast(19, "features.csv row");
    EXPECT_GT(row.integer(1, "tracks") + row.integer(2, "new"), 20);
    EXPECT_GT(row.integer(3, "stereo_matches"), 10);
    for (size_t k = 10; k < 19; ++k) EXPECT_TRUE(row.text(k).empty()) << k;  // the back end's
    ++rows;
  }
  EXPECT_EQ(rows, info_.frames);

  const YAML::Node json = YAML::LoadFile(run + "/run.json");
  EXPECT_EQ(json["version"].as<std::string>(), HVIO_PROJECT_VERSION);
  EXPECT_EQ(json["dataset"].as<std::string>(), dataset());
  EXPECT_EQ(json["config"]["estimator"]["init"]["method"].as<std::string>(), "homography");
  ASSERT_EQ(json["phases"].size(), 1u);
  EXPECT_EQ(json["phases"][0]["name"].as<std::string>(), "imu_only");
  EXPECT_EQ(json["phases"][0]["t_start_ns"].as<int64_t>(), test::TinyDataset::kT0Ns);
  EXPECT_EQ(json["phases"][0]["t_end_ns"].as<int64_t>(),
            test::TinyDataset::kT0Ns + secondsToNs(2.0));
  const YAML::Node init = json["init"];
  EXPECT_EQ(init["method"].as<std::string>(), "homography");
  EXPECT_FALSE(init["success"].as<bool>());
  for (const char* key :
       {"t_ns", "window_t_start_ns", "window_t_end_ns", "chosen_solution", "scale",
        "homography_inliers", "scale_eq8_m", "scale_plane_m", "scale_imu_m", "scale_imu_sigma_m",
        "scale_source", "bias_gyro_before_radps", "bias_gyro_radps"}) {
    EXPECT_TRUE(init[key].IsNull()) << key;
  }
  EXPECT_EQ(init["homography_indicator"].size(), 0u);
  EXPECT_EQ(init["pairs"].size(), 0u);
  EXPECT_EQ(json["counts"]["stereo_frames"].as<int>(), info_.frames);
  EXPECT_EQ(json["counts"]["imu_samples"].as<int>(), info_.imu_samples);
  EXPECT_EQ(json["counts"]["trajectory_rows"].as<int>(), info_.frames);
  EXPECT_TRUE(json["alignment"]["at_rest"].as<bool>());
  for (const char* stage : {"read", "frontend", "imu", "total"}) {
    EXPECT_GE(json["timing_ms"][stage].as<double>(), 0.0) << stage;
  }
  EXPECT_GT(json["real_time_factor"].as<double>(), 0.0);
}

TEST_F(RunTest, OverridesReachTheRunAndAPreviousRunIsReplaced) {
  runEstimator(options("run"));
  runEstimator(options("run", {"estimator.init.method=pnp"}));
  const YAML::Node json = YAML::LoadFile(tmp_ / "run/run.json");
  EXPECT_EQ(json["init"]["method"].as<std::string>(), "pnp");
  EXPECT_EQ(json["config_overrides"][0].as<std::string>(), "estimator.init.method=pnp");
}

TEST_F(RunTest, FramesBetweenImuSamplesGetInterpolatedStates) {
  const std::string offset_data = tmp_ / "offset";
  const test::TinyDataset info = test::writeTinyDataset(offset_data, 1.5, 2'500'000);
  RunOptions o = options("run");
  o.dataset_dir = offset_data;
  runEstimator(o);
  const StateTrajectory traj = readStateCsv(tmp_ / "run/trajectory.csv");
  ASSERT_EQ(traj.states.size(), static_cast<size_t>(info.frames));
  EXPECT_EQ(traj.states.front().t_ns, test::TinyDataset::kT0Ns + 2'500'000);
}

TEST_F(RunTest, BadInputThrowsInputErrorAndWritesNothing) {
  const auto expectNoOutput = [&] {
    EXPECT_FALSE(fs::exists(tmp_ / "run"));
    EXPECT_FALSE(test::hasSiblingLeftovers(tmp_ / "run"));
  };
  RunOptions missing = options("run");
  missing.dataset_dir = tmp_ / "no_such_dataset";
  EXPECT_EQ(test::expectInputError([&] { runEstimator(missing); }).file(), missing.dataset_dir);
  expectNoOutput();

  const InputError unknown = test::expectInputError(
      [&] { runEstimator(options("run", {"estimator.frontend.max_featurs=3"})); });
  EXPECT_EQ(unknown.field(), "estimator.frontend.max_featurs");
  expectNoOutput();

  EXPECT_EQ(
      test::expectInputError([&] { runEstimator(options("run", {"estimator.init"})); }).file(),
      "--set");
  expectNoOutput();

  EXPECT_EQ(test::expectInputError([&] {
              runEstimator(options("run", {"estimator.init.method=magic"}));
            }).field(),
            "estimator.init.method");
  expectNoOutput();

  RunOptions bad_config = options("run");
  bad_config.config_file = tmp_ / "no_such.yaml";
  test::expectInputError([&] { runEstimator(bad_config); });
  expectNoOutput();

  EXPECT_EQ(test::expectInputError([&] { runEstimator(options("no/such/parent/run")); }).field(),
            "--out");
  test::writeText(tmp_ / "a_file", "x");
  EXPECT_EQ(test::expectInputError([&] { runEstimator(options("a_file")); }).field(), "--out");
  EXPECT_EQ(test::readText(tmp_ / "a_file"), "x");

  // An existing folder that is not a run is never replaced.
  test::writeText(tmp_ / "run/precious.txt", "keep me");
  test::expectInputError([&] { runEstimator(options("run")); });
  EXPECT_EQ(test::readText(tmp_ / "run/precious.txt"), "keep me");
}

// Replaces the first `from` in the dataset file `name` (under mav0/) by `to`; returns its path.
std::string editDatasetFile(const std::string& dataset, const std::string& name,
                            const std::string& from, const std::string& to) {
  std::string path = dataset + "/mav0/" + name;
  std::string text = test::readText(path);
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  test::writeText(path, text);
  return path;
}

TEST_F(RunTest, ImagesOfAnotherSizeThanCalibratedAreBadInput) {
  const std::string yaml = editDatasetFile(dataset(), "cam1/sensor.yaml", "resolution: [320, 200]",
                                           "resolution: [640, 400]");
  const InputError e = test::expectInputError([&] { runEstimator(options("run")); });
  EXPECT_EQ(e.file(), yaml);
  EXPECT_EQ(e.field(), "resolution");
  EXPECT_FALSE(fs::exists(tmp_ / "run"));
}

TEST_F(RunTest, AnImuThatIsNotTheBodyIsBadInput) {
  const std::string yaml =
      editDatasetFile(dataset(), "imu0/sensor.yaml", "data: [1, 0, 0, 0,", "data: [1, 0, 0, 0.1,");
  const InputError e = test::expectInputError([&] { runEstimator(options("run")); });
  EXPECT_EQ(e.file(), yaml);
  EXPECT_EQ(e.field(), "T_BS");
}

TEST_F(RunTest, ADatasetWithoutImuIsBadInput) {
  test::writeText(dataset() + "/mav0/imu0/data.csv",
                  "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
                  "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n");
  const InputError e = test::expectInputError([&] { runEstimator(options("run")); });
  EXPECT_EQ(e.file(), dataset() + "/mav0/imu0/data.csv");
  EXPECT_FALSE(fs::exists(tmp_ / "run"));
}

// The command line maps InputError to exit code 2 and success to 0.
int runCli(const std::string& args) { return test::runHvio("-q run " + args).exit_code; }

// Damaged datasets through the whole pipeline (tests/mutate.h): a run either completes with
// its outputs or throws an InputError and writes nothing.
TEST_F(RunTest, DamagedDatasetRunsOrIsRejectedWithoutOutput) {
  const std::string out = tmp_ / "run";
  uint64_t seed = 60;
  for (const char* file : {"imu0/data.csv", "cam0/data.csv", "cam1/data.csv", "imu0/sensor.yaml"}) {
    const test::MutationOutcome outcome =
        test::mutateAndConsume(dataset() + "/mav0/" + file, seed++, 25, [&] {
          fs::remove_all(out);
          try {
            runEstimator(options("run"));
          } catch (const InputError&) {
            EXPECT_FALSE(fs::exists(out));
            EXPECT_FALSE(test::hasSiblingLeftovers(out));
            throw;
          }
          EXPECT_TRUE(fs::exists(out + "/run.json"));
          EXPECT_TRUE(fs::exists(out + "/trajectory.csv"));
        });
    EXPECT_GT(outcome.rejected, 0) << file;
  }
}

TEST_F(RunTest, CommandLineExitCodes) {
  const std::string out = tmp_ / "cli_run";
  const std::string base = " --config configs/sim_downward.yaml --out " + out;
  EXPECT_EQ(runCli("--dataset " + (tmp_ / "missing") + base), 2);
  EXPECT_EQ(runCli("--dataset " + dataset() + base + " --set estimator.bogus=1"), 2);
  EXPECT_EQ(runCli("--dataset " + dataset() + base + " --set noequals"), 2);
  EXPECT_EQ(runCli("--dataset " + dataset() + " --config configs/sim_downward.yaml"), 2);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(runCli("--dataset " + dataset() + base + " --set estimator.pixel_deviation.mode=fixed"),
            0);
  EXPECT_TRUE(fs::exists(out + "/run.json"));
}

}  // namespace
}  // namespace hvio::estimator
