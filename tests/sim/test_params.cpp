#include <filesystem>
#include <set>

#include <gtest/gtest.h>

#include "io/asl_files.h"
#include "io/data_source.h"
#include "io/sensor_yaml.h"
#include "mutate.h"
#include "sim/simulate.h"
#include "sim_fixture.h"
#include "test_utils.h"

namespace hvio::sim {
namespace {

namespace fs = std::filesystem;

TEST(SimParams, ScenariosLoadWithEveryKeyUsed) {
  for (const char* name : {"vertical_takeoff", "oblique_takeoff", "long_flight"}) {
    const SimParams p = sim::loadScenario(std::string("configs/sim/") + name + ".yaml", {});
    EXPECT_EQ(p.scene, SceneType::kHelipad);
    EXPECT_GE(p.waypoints[1].t_s, 2.0);  // 2-5 s at rest on the ground
    EXPECT_LE(p.waypoints[1].t_s, 5.0);
    EXPECT_EQ(p.waypoints[1].p_w_b, p.waypoints[0].p_w_b);
  }
  const SimParams lf = sim::loadScenario("configs/sim/long_flight.yaml", {});
  EXPECT_NEAR(lf.waypoints.back().t_s, 290.0, 10.0);
}

TEST(SimParams, OverridesReachTheParams) {
  const SimParams p = sim::loadScenario(
      "configs/sim/oblique_takeoff.yaml",
      {"seed=3", "duration_s=6", "scene=lawn", "imu.model=adis16448", "camera.width=1280",
       "camera.height=800", "rtk.lever_arm_m=[0.1, 0.2, 0.3]"});
  EXPECT_EQ(p.seed, 3u);
  EXPECT_DOUBLE_EQ(p.duration_s, 6.0);
  EXPECT_EQ(p.scene, SceneType::kLawn);
  EXPECT_DOUBLE_EQ(p.imu.gyro_noise_density, 1.6968e-4);
  const Calibration calib = makeCalibration(p);
  EXPECT_EQ(calib.cam0.model.width(), 1280);
  // Same field of view at twice the resolution: twice the focal length.
  EXPECT_NEAR(calib.cam0.model.fu(), 2.0 * makeCalibration(SimParams{}).cam0.model.fu(), 1e-9);
  EXPECT_EQ(calib.rtk->p_b_antenna, Vec3(0.1, 0.2, 0.3));
}

TEST(SimParams, RigIsDownwardLookingTiltedWithLeverArmAndBaseline) {
  const Calibration calib = makeCalibration(SimParams{});
  const Mat3 R_b_c0 = calib.cam0.T_b_c.rotation();
  const double tilt_deg = std::acos(-R_b_c0.col(2).z()) * 180.0 / M_PI;  // optical axis vs -z_b
  EXPECT_GT(tilt_deg, 1.0);
  EXPECT_LT(tilt_deg, 6.0);
  EXPECT_GT(calib.cam0.T_b_c.translation().norm(), 0.05);
  EXPECT_NEAR(calib.T_c0_c1().translation().norm(), 0.1, 1e-12);
  EXPECT_GT(calib.T_c0_c1().translation().x(), 0.0);  // cam1 is to the right of cam0
  EXPECT_EQ(calib.cam0.model.distortionModel(), DistortionModel::kRadTan);
}

struct BadValue {
  std::string assignment;
  std::string field;
};

TEST(SimParams, InvalidValuesNameTheirKey) {
  for (const BadValue& bad : std::vector<BadValue>{
           {"duration_s=-1", "duration_s"},
           {"scene=moon", "scene"},
           {"seed=-2", "seed"},
           {"imu.model=tactical", "imu.model"},
           {"imu.gyroscope_noise_density=-1", "imu.gyroscope_noise_density"},
           {"imu.rate_hz=300", "imu.rate_hz"},
           {"camera.rate_hz=30", "camera.rate_hz"},
           {"rtk.rate_hz=0", "rtk.rate_hz"},
           {"camera.width=0", "camera.width"},
           {"camera.hfov_deg=170", "camera.hfov_deg"},
           {"camera.distortion=[1, 2]", "camera.distortion"},
           {"render.exposure_ms=60", "render.exposure_ms"},
           {"render.max_blur_samples=0", "render.max_blur_samples"},
           {"render.threads=0", "render.threads"},
           {"render.albedo_cache_mb=-1", "render.albedo_cache_mb"},
           {"render.albedo_cache_mb=1e9", "render.albedo_cache_mb"},
           {"scene_texture.size=1000", "scene_texture.size"},
           {"lawn.intersection=bisection", "lawn.intersection"},
           {"trajectory.waypoints=[0, 0, 0, 1]", "trajectory.waypoints"},
           {"trajectory.waypoints=[0, 0, 0, 1, 0, 0, 0, 0, 2, 0]", "trajectory.waypoints"},
           {"trajectory.waypoints=[1, 0, 0, 1, 0, 2, 0, 0, 2, 0]", "trajectory.waypoints"},
           {"trajectory.waypoints=[0, 0, 0, 1, 0, 2, 0, 0, -1, 0]", "trajectory.waypoints"},
           {"trajectory.vibration.frequencies_hz=[40, -1]", "trajectory.vibration.frequencies_hz"},
           {"rtk.origin_latitude_deg=95", "rtk.origin_latitude_deg"},
           {"start_time_s=-1", "start_time_s"},
           {"camera.width=9000", "camera.width"},
           {"camera.height=8", "camera.height"},
           {"camera.rate_hz=16", "camera.rate_hz"},  // 62.5 ms is not a multiple of 5 ms
           {"rtk.sigma_horizontal_m=-0.1", "rtk.sigma_horizontal_m"},
           {"rtk.latency_s=-0.1", "rtk.latency_s"},
           {"rtk.correlated.time_s=0", "rtk.correlated.time_s"},
           {"rtk.float.episodes_per_min=-1", "rtk.float.episodes_per_min"},
           {"rtk.single.mean_duration_s=0", "rtk.single.mean_duration_s"},
           {"rtk.dropout.sigma_vertical_m=1", "rtk.dropout.sigma_vertical_m"},  // it has none
           {"render.vignetting=1.5", "render.vignetting"},
           {"render.brightness=0", "render.brightness"},
           {"illumination.cloud_cover=2", "illumination.cloud_cover"},
           {"imu.noise=maybe", "imu.noise"},
           {"trajectory.vibration.ramp_s=0", "trajectory.vibration.ramp_s"}}) {
    const InputError e = test::expectInputError(
        [&] { sim::loadScenario("configs/sim/vertical_takeoff.yaml", {bad.assignment}); });
    EXPECT_EQ(e.field(), bad.field) << bad.assignment << ": " << e.what();
  }
}

TEST(SimParams, UnknownKeyIsReported) {
  const InputError e = test::expectInputError(
      [] { sim::loadScenario("configs/sim/vertical_takeoff.yaml", {"camera.widht=320"}); });
  EXPECT_EQ(e.field(), "camera.widht");
}

TEST(Simulate, WritesAnAslDatasetWithAlignedTimestampsAndTruth) {
  test::TempDir dir;
  std::vector<std::string> overrides = test::smallSimOverrides();
  overrides.push_back("duration_s=1.0");
  const SimParams params = sim::loadScenario("configs/sim/vertical_takeoff.yaml", overrides);
  size_t last_done = 0, last_total = 0;
  simulate(params, dir / "ds", [&](size_t done, size_t total) {
    EXPECT_EQ(done, last_done + 1);
    last_done = done;
    last_total = total;
  });
  EXPECT_EQ(last_done, 21u);  // 1 s at 20 Hz, both ends included
  EXPECT_EQ(last_total, 21u);
  EXPECT_FALSE(test::hasSiblingLeftovers(dir / "ds"));

  const std::string mav0 = dir / "ds/mav0";
  const auto gt = readStateCsv(mav0 + "/state_groundtruth_estimate0/data.csv");
  ASSERT_TRUE(gt.has_velocity);
  ASSERT_EQ(gt.states.size(), 201u);  // 200 Hz
  EXPECT_GT(gt.states.front().t_ns, 0);
  EXPECT_EQ(gt.states[1].t_ns - gt.states[0].t_ns, 5'000'000);
  std::set<int64_t> gt_times, imu_times;
  for (const NavState& s : gt.states) gt_times.insert(s.t_ns);
  forEachTimedRow(mav0 + "/imu0/data.csv",
                  [&](const CsvRow&, int64_t t_ns) { imu_times.insert(t_ns); });
  EXPECT_EQ(gt_times, imu_times);
  int frames = 0;
  forEachTimedRow(mav0 + "/cam0/data.csv", [&](const CsvRow& row, int64_t t_ns) {
    EXPECT_TRUE(gt_times.count(t_ns)) << t_ns;
    EXPECT_TRUE(fs::exists(mav0 + "/cam1/data/" + row.text(1)));
    ++frames;
  });
  EXPECT_EQ(frames, 21);
  // The ground truth's bias columns are the simulated biases, starting at the initial ones.
  EXPECT_LT((gt.states.front().bias_gyro_radps - params.imu.gyro_bias0_radps).norm(), 1e-9);
  EXPECT_GT((gt.states.back().bias_accel_mps2 - params.imu.accel_bias0_mps2).norm(), 0.0);

  const ImuCalibration imu = readImuSensorYaml(mav0 + "/imu0/sensor.yaml");
  EXPECT_DOUBLE_EQ(imu.gyro_noise_density, params.imu.gyro_noise_density);
  EXPECT_DOUBLE_EQ(imu.accel_random_walk, params.imu.accel_random_walk);
  EXPECT_LT((imu.T_b_s.matrix() - Mat4::Identity()).norm(), 1e-12);
  const RtkCalibration rtk = readRtkSensorYaml(mav0 + "/rtk0/sensor.yaml");
  EXPECT_LT((rtk.p_b_antenna - params.rtk.p_b_antenna_m).norm(), 1e-9);
  const auto rtk_samples = readRtkCsv(mav0 + "/rtk0/data.csv");
  EXPECT_EQ(rtk_samples.size(), 11u);  // 10 Hz
  for (const RtkSample& s : rtk_samples) EXPECT_EQ(s.fix, 4);
  const CameraCalibration cam1 = readCameraSensorYaml(mav0 + "/cam1/sensor.yaml");
  EXPECT_LT((cam1.T_b_c.matrix() - makeCalibration(params).cam1.T_b_c.matrix()).norm(), 1e-9);

  // The dataset opens through the project's reader.
  const auto source = openAslDataset(dir / "ds");
  EXPECT_EQ(source->numStereoFrames(), 21u);
}

TEST(Simulate, DurationLongerThanTheTrajectoryHoldsTheLastWaypoint) {
  test::TempDir dir;
  std::vector<std::string> overrides = test::smallSimOverrides();
  overrides.insert(overrides.end(), {"trajectory.waypoints=[0, 0, 0, 0.2, 0, 0.5, 0, 0, 0.5, 0]",
                                     "duration_s=1.5", "camera.rate_hz=10"});
  simulate(sim::loadScenario("configs/sim/vertical_takeoff.yaml", overrides), dir / "ds");
  const auto gt = readStateCsv(dir / "ds/mav0/state_groundtruth_estimate0/data.csv").states;
  ASSERT_EQ(gt.size(), 301u);
  EXPECT_NEAR(gt.back().p_w_b.z(), 0.5, 1e-3);
  EXPECT_LT(gt.back().v_w_b.norm(), 0.01);  // vibration only
}

TEST(Simulate, DurationIsNotShortenedByRounding) {
  test::TempDir dir;
  std::vector<std::string> overrides = test::smallSimOverrides();
  overrides.push_back("duration_s=1.15");  // 1.15 * 200 = 229.99999999999997 in doubles
  simulate(sim::loadScenario("configs/sim/vertical_takeoff.yaml", overrides), dir / "ds");
  EXPECT_EQ(readStateCsv(dir / "ds/mav0/state_groundtruth_estimate0/data.csv").states.size(), 231u);
}

TEST(Simulate, RefusesToReplaceSomethingThatIsNotADataset) {
  test::TempDir dir;
  test::writeText(dir / "file", "not a dataset");
  std::vector<std::string> overrides = test::smallSimOverrides();
  overrides.push_back("duration_s=0.1");
  const SimParams params = sim::loadScenario("configs/sim/vertical_takeoff.yaml", overrides);
  test::expectInputError([&] { simulate(params, dir / "file"); });
  EXPECT_EQ(test::readText(dir / "file"), "not a dataset");
}

// A damaged scenario (tests/mutate.h) loads or is rejected with an InputError naming a file.
TEST(SimParams, DamagedScenarioLoadsOrIsRejected) {
  const test::TempDir tmp;
  const std::string path = tmp / "long_flight.yaml";
  test::writeText(path, test::readText("configs/sim/long_flight.yaml"));
  const test::MutationOutcome outcome =
      test::mutateAndConsume(path, 8, 300, [&] { sim::loadScenario(path, {}); });
  EXPECT_GT(outcome.rejected, 0);
  EXPECT_GT(outcome.read, 0);
}

}  // namespace
}  // namespace hvio::sim
