#include "eval/evaluate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <random>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "core/error.h"
#include "eval/fixture.h"
#include "eval/report.h"
#include "mutate.h"
#include "test_utils.h"

namespace hvio::eval {
namespace {
namespace fs = std::filesystem;
using test::FixtureOptions;

// RTK is interpolated linearly between 10 Hz fixes of a curved path: the chord error is at most
// |a| dt^2 / 8 = 0.2 m/s^2 * 0.01 s^2 / 8 = 2.5e-4 m (plus the lever arm swinging at 0.05 rad/s:
// 0.2 m * (0.005 rad)^2 / 8, negligible), and rtk0/data.csv rounds altitudes to 4 decimals
// (+-0.05 mm; latitude and longitude to 1e-10 deg, ~1e-5 m). 5e-4 m bounds their sum.
constexpr double kInterpTolM = 5e-4;

// tmp holding the fixture dataset and run.
std::string fixtureDir(const hvio::test::TempDir& tmp, const FixtureOptions& options = {}) {
  test::writeFixture(tmp.path(), options);
  return tmp.path();
}

EvalOptions datasetOptions(const std::string& dir) {
  EvalOptions o;
  o.dataset_dir = dir + "/dataset";
  o.run_dir = dir + "/run";
  o.plots = false;
  return o;
}

// Expected long-term statistics from the fixture's drift, over estimate rows from t_start_s.
struct Expected {
  Vec3 sum_sq = Vec3::Zero();
  size_t n = 0;
  Vec3 final_error = Vec3::Zero();
};

Expected expectedDrift(double t_start_s) {
  Expected e;
  for (const NavState& s : test::estimateStates()) {
    const double t = nsToSeconds(s.t_ns - test::kT0Ns);
    if (t + 1e-9 < t_start_s) continue;
    e.sum_sq += test::drift(t).cwiseAbs2();
    e.final_error = test::drift(t);
    ++e.n;
  }
  return e;
}

TEST(Evaluate, KnownDriftAfterTheInitWindowWithLeverArmAndPosYaw) {
  const hvio::test::TempDir tmp;
  const std::string dir = fixtureDir(tmp);
  const EvalResult r = evaluateRun(datasetOptions(dir));
  const Metrics& m = r.metrics;

  ASSERT_TRUE(m.init_window);
  EXPECT_NEAR(m.init_window->t_start_s, 4.5, 1e-9);  // the estimate starts at 0.5 s
  EXPECT_NEAR(m.init_window->t_end_s, 6.5, 1e-9);
  EXPECT_EQ(m.init_window->samples, 41u);  // 20 Hz over 2 s, both ends
  EXPECT_LT(m.init_window->translation_m->norm, kInterpTolM);
  // Ground truth at 200 Hz contains every estimate time: velocity and attitude are exact.
  ASSERT_TRUE(m.init_window->velocity_mps);
  EXPECT_LT(m.init_window->velocity_mps->norm, 1e-6);
  ASSERT_TRUE(m.init_window->euler_deg);
  EXPECT_LT(m.init_window->euler_deg->norm(), 1e-6);

  const Expected e = expectedDrift(test::kWindowStartS);
  const Vec3 ate = (e.sum_sq / static_cast<double>(e.n)).cwiseSqrt();
  EXPECT_NEAR(m.long_term.ate_m.x, ate.x(), kInterpTolM);
  EXPECT_NEAR(m.long_term.ate_m.y, 0.0, kInterpTolM);
  EXPECT_NEAR(m.long_term.ate_m.z, ate.z(), kInterpTolM);
  EXPECT_NEAR(m.long_term.final_drift_m, e.final_error.norm(), kInterpTolM);
  EXPECT_NEAR(m.long_term.max_abs_error_m.x(), 0.02 * (29.5 - test::kWindowEndS), kInterpTolM);
  EXPECT_NEAR(m.long_term.duration_s, 29.5 - 5.0, 1e-9);
  double distance = 0.0;
  Vec3 previous = Vec3::Zero();
  for (const NavState& s : test::estimateStates()) {
    const double t = nsToSeconds(s.t_ns - test::kT0Ns);
    if (t + 1e-9 < test::kWindowStartS) continue;
    if (t > test::kWindowStartS + 1e-9) distance += (test::truthPosition(t) - previous).norm();
    previous = test::truthPosition(t);
  }
  // Distance runs along the ground truth, which holds every estimate time (9 digits in the csv).
  EXPECT_EQ(m.long_term.distance_source, "groundtruth");
  EXPECT_NEAR(m.long_term.distance_m, distance, 1e-6 * distance);
  ASSERT_TRUE(m.long_term.drift_percent);
  EXPECT_NEAR(*m.long_term.drift_percent,
              100.0 * m.long_term.final_drift_m / m.long_term.distance_m, 1e-9);
  EXPECT_TRUE(m.initialized.value_or(false));
  EXPECT_NEAR(m.init_time_s.value_or(-1.0), 6.5, 1e-9);
  EXPECT_NEAR(m.real_time_factor.value_or(-1.0), 1.5, 1e-12);
  EXPECT_TRUE(fs::exists(r.metrics_json));
  EXPECT_TRUE(fs::exists(r.errors_csv));
  EXPECT_TRUE(fs::exists(r.table_md));

  // E is centred on the first RTK fix, the antenna at t = 0, so the ground truth's ENU world is
  // shifted by minus that antenna position. rtk0/data.csv stores the altitude to 0.1 mm (4
  // decimals) and latitude and longitude to 1e-10 deg (~1e-5 m), which bounds the error of that
  // origin to ~6e-5 m; the tangent planes being 0.2 m apart rotates them by ~3e-8 rad,
  // negligible.
  const YAML::Node j = YAML::LoadFile(r.metrics_json);
  const Vec3 offset(j["reference"]["groundtruth_offset_enu_m"]["x"].as<double>(),
                    j["reference"]["groundtruth_offset_enu_m"]["y"].as<double>(),
                    j["reference"]["groundtruth_offset_enu_m"]["z"].as<double>());
  EXPECT_LT((offset + test::truthAttitude(0.0) * test::kLeverArm).norm(), 1e-4);
  EXPECT_LT(j["reference"]["groundtruth_offset_residual_m"].as<double>(), kInterpTolM);
  EXPECT_EQ(j["reference"]["rtk_rows_skipped_not_fixed"].as<int>(), 0);
  EXPECT_EQ(j["association"]["rows_outside_reference"].as<int>(), 0);
  // The 2 s window moves ~0.9 m (RMS spread 0.27 m), under the 0.3 m of a trustworthy yaw.
  EXPECT_EQ(j["alignment"]["yaw_from"].as<std::string>(), "reference_attitude");
}

YAML::Node readMetrics(const EvalResult& r) { return YAML::LoadFile(r.metrics_json); }

std::vector<double> lastErrorsRow(const std::string& errors_csv) {
  std::ifstream csv(errors_csv);
  std::string line;
  std::string last;
  while (std::getline(csv, line)) last = line;
  std::vector<double> v;
  std::stringstream ss(last);
  for (std::string f; std::getline(ss, f, ',');) v.push_back(std::stod(f));
  return v;
}

// A rig at rest for 3 s, climbing straight up by climb_m over 6 s (cosine speed profile), at rest
// again until 20 s; climb_m = 0 is at rest throughout.
Vec3 climbPosition(double t, double climb_m) {
  const double s = std::clamp((t - 3.0) / 6.0, 0.0, 1.0);
  return Vec3(0.0, 0.0, 0.2 + climb_m * 0.5 * (1.0 - std::cos(M_PI * s)));
}

// RTK at 10 Hz with the simulator's Gaussian noise (1, 1, 2 cm, in the std columns), no lever
// arm, an exact estimate at 20 Hz without run.json and, if asked, ground truth at 200 Hz, in tmp.
std::string noisyClimbDir(const hvio::test::TempDir& tmp, double climb_m, bool groundtruth) {
  const std::string dir = tmp.path();
  const std::string mav0 = dir + "/dataset/mav0";
  fs::create_directories(mav0 + "/rtk0");
  fs::create_directories(dir + "/run");
  const GeographicLib::LocalCartesian origin(47.3977, 8.5456, 410.0);
  const Vec3 sigma(0.01, 0.01, 0.02);
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  std::vector<RtkSample> rtk;
  for (int i = 0; i <= 200; ++i) {
    const Vec3 p = climbPosition(i / 10.0, climb_m) +
                   sigma.cwiseProduct(Vec3(normal(rng), normal(rng), normal(rng)));
    RtkSample r;
    r.t_ns = test::kT0Ns + secondsToNs(i / 10.0);
    origin.Reverse(p.x(), p.y(), p.z(), r.latitude_deg, r.longitude_deg, r.altitude_m);
    r.std_enu_m = sigma;
    rtk.push_back(r);
  }
  writeRtkCsv(mav0 + "/rtk0/data.csv", rtk);
  writeRtkSensorYaml(mav0 + "/rtk0/sensor.yaml", RtkCalibration{}, "test antenna");
  const auto states = [&](int rate_hz) {
    std::vector<NavState> out;
    for (int i = 0; i <= 20 * rate_hz; ++i) {
      NavState s;
      s.t_ns = test::kT0Ns + secondsToNs(static_cast<double>(i) / rate_hz);
      s.p_w_b = climbPosition(static_cast<double>(i) / rate_hz, climb_m);
      out.push_back(s);
    }
    return out;
  };
  if (groundtruth) {
    fs::create_directories(mav0 + "/state_groundtruth_estimate0");
    writeStateCsv(mav0 + "/state_groundtruth_estimate0/data.csv", states(200));
  }
  writeStateCsv(dir + "/run/trajectory.csv", states(20));
  return dir;
}

TEST(EvaluateDistance, NoisyRtkAtRestIsNoDistanceNoDriftPercentNoRpe) {
  const hvio::test::TempDir tmp;
  // The raw polyline through 200 noisy fixes is ~200 * 3.5 cm = 7 m (the mean distance between
  // two fixes with 1, 1, 2 cm noise); the noise-suppressed track keeps it one group.
  const EvalResult r = evaluateRun(datasetOptions(noisyClimbDir(tmp, 0.0, false)));
  const LongTermMetrics& lt = r.metrics.long_term;
  EXPECT_EQ(lt.distance_source, "rtk_noise_suppressed");
  EXPECT_LT(lt.distance_m, 0.01);
  EXPECT_FALSE(lt.drift_percent);
  EXPECT_TRUE(lt.rpe.empty());
  const YAML::Node j = readMetrics(r);
  EXPECT_EQ(j["long_term"]["distance_source"].as<std::string>(), "rtk_noise_suppressed");
  EXPECT_TRUE(j["long_term"]["drift_percent_of_distance"].IsNull());
}

TEST(EvaluateDistance, NoisyRtkOnAStraightClimbMeasuresTheClimb) {
  const hvio::test::TempDir tmp;
  // At rest at both ends, the first and last group means are the end points to
  // |sigma| / sqrt(30 rows) ~ 5 mm; between them the means lie on the line up to their own
  // noise, which lengthens each ~15 cm group by ~(1.5 cm)^2 / (2 * 15 cm) ~ 1 mm (< 1 %). 2 %
  // bounds both; the raw RTK polyline is ~+100 % (see above).
  const EvalResult r = evaluateRun(datasetOptions(noisyClimbDir(tmp, 5.8, false)));
  EXPECT_EQ(r.metrics.long_term.distance_source, "rtk_noise_suppressed");
  EXPECT_NEAR(r.metrics.long_term.distance_m, 5.8, 0.02 * 5.8);
}

TEST(EvaluateDistance, GroundTruthPathIsUsedWhenPresent) {
  const hvio::test::TempDir tmp;
  // The ground truth holds every estimate time and climbs monotonically by 5.8 m: its path is
  // 5.8 m to the 9 decimals of the csv; the RPE segments are 10..50 % of it.
  const EvalResult r = evaluateRun(datasetOptions(noisyClimbDir(tmp, 5.8, true)));
  const LongTermMetrics& lt = r.metrics.long_term;
  EXPECT_EQ(lt.distance_source, "groundtruth");
  EXPECT_NEAR(lt.distance_m, 5.8, 1e-6);
  std::vector<double> segments;
  for (const RpeSegment& s : lt.rpe) segments.push_back(s.segment_m);
  EXPECT_EQ(segments, defaultRpeSegments(5.8));
}

TEST(Evaluate, NedReexpressesTheSameErrors) {
  const hvio::test::TempDir tmp;
  const std::string dir = fixtureDir(tmp);
  EvalOptions o = datasetOptions(dir);
  const Metrics enu = evaluateRun(o).metrics;
  o.frame = EvalFrame::kNed;
  const EvalResult r = evaluateRun(o);
  const Metrics& ned = r.metrics;
  EXPECT_NEAR(ned.long_term.ate_m.x, enu.long_term.ate_m.y, 1e-12);  // north
  EXPECT_NEAR(ned.long_term.ate_m.y, enu.long_term.ate_m.x, 1e-12);  // east
  EXPECT_NEAR(ned.long_term.ate_m.z, enu.long_term.ate_m.z, 1e-12);  // down = -up
  EXPECT_NEAR(ned.long_term.ate_m.norm, enu.long_term.ate_m.norm, 1e-12);
  EXPECT_EQ(readMetrics(r)["frame"].as<std::string>(), "ned");
  // The drift is -0.01 m/s up: +0.01 m/s down in the last errors.csv row.
  const std::vector<double> v = lastErrorsRow(r.errors_csv);
  EXPECT_NEAR(v[11], 0.01 * (29.5 - test::kWindowEndS), kInterpTolM);  // e_z
  EXPECT_NEAR(v[10], 0.02 * (29.5 - test::kWindowEndS), kInterpTolM);  // e_y (east)
}

TEST(Evaluate, WithoutGroundTruthVelocityAndAttitudeAreNullNotZero) {
  const hvio::test::TempDir tmp;
  FixtureOptions f;
  f.groundtruth = false;
  const std::string dir = fixtureDir(tmp, f);
  const EvalResult r = evaluateRun(datasetOptions(dir));
  ASSERT_TRUE(r.metrics.init_window);
  EXPECT_FALSE(r.metrics.init_window->velocity_mps);
  EXPECT_FALSE(r.metrics.init_window->euler_deg);
  EXPECT_LT(r.metrics.init_window->translation_m->norm, kInterpTolM);
  const YAML::Node j = readMetrics(r);
  EXPECT_TRUE(j["init_window"]["rmse_velocity_mps"].IsNull());
  EXPECT_TRUE(j["init_window"]["rmse_euler_deg"].IsNull());
  EXPECT_TRUE(j["init_window"]["rmse_translation_m"].IsMap());
  EXPECT_TRUE(j["long_term"]["rpe"][0]["rot_rmse_deg"].IsNull());
}

TEST(Evaluate, GroundTruthAloneIsTheReferenceLikeEuroc) {
  const hvio::test::TempDir tmp;
  FixtureOptions f;
  f.rtk = false;
  const std::string dir = fixtureDir(tmp, f);
  const EvalResult r = evaluateRun(datasetOptions(dir));
  const Expected e = expectedDrift(test::kWindowStartS);
  // Ground truth holds every estimate time: no interpolation error at all.
  EXPECT_NEAR(r.metrics.long_term.final_drift_m, e.final_error.norm(), 1e-6);
  EXPECT_LT(r.metrics.init_window->translation_m->norm, 1e-6);
  EXPECT_TRUE(readMetrics(r)["reference"]["rtk_rows"].IsNull());
}

TEST(Evaluate, NotFixedRtkRowsAreSkippedCountedAndMakeAGap) {
  const hvio::test::TempDir tmp;
  FixtureOptions f;
  f.float_from_s = 12.0;  // fixes 12.0 .. 13.0 s are float: 11.9 -> 13.1 is a 1.2 s gap
  f.float_to_s = 13.05;
  const std::string dir = fixtureDir(tmp, f);
  const EvalResult r = evaluateRun(datasetOptions(dir));
  const YAML::Node j = readMetrics(r);
  EXPECT_EQ(j["reference"]["rtk_rows"].as<int>(), 301);
  EXPECT_EQ(j["reference"]["rtk_rows_skipped_not_fixed"].as<int>(), 11);
  // Estimate rows at 20 Hz strictly inside (11.9, 13.1) s: 11.95 .. 13.05, 23 rows.
  EXPECT_EQ(j["association"]["rows_in_reference_gaps"].as<int>(), 23);
  EXPECT_EQ(j["association"]["associated_rows"].as<int>(), 581 - 23);
  EXPECT_NEAR(j["reference"]["rtk_fixed_fraction"].as<double>(), 290.0 / 301.0, 1e-12);
  EXPECT_NEAR(j["association"]["fraction_with_reference"].as<double>(), 558.0 / 581.0, 1e-12);
  std::ifstream csv(r.errors_csv);
  std::string line;
  while (std::getline(csv, line)) {
    if (line[0] == '#') continue;
    const double t = std::stod(line.substr(0, line.find(','))) + 0.5;
    EXPECT_FALSE(t > 11.9 + 1e-6 && t < 13.1 - 1e-6) << "row inside the gap at " << t;
  }
}

// RTK rows written 0.15 s after their position's time: with rtk0/sensor.yaml's latency_s the
// evaluator moves them back and the errors are those without latency; without it the rig's
// motion over 0.15 s shows up as error.
TEST(Evaluate, RtkLatencyFromSensorYamlIsTakenOff) {
  const auto initError = [](const FixtureOptions& f) {
    const hvio::test::TempDir tmp;
    const EvalResult r = evaluateRun(datasetOptions(fixtureDir(tmp, f)));
    EXPECT_EQ(readMetrics(r)["reference"]["rtk_latency_s"].as<double>(),
              f.latency_in_sensor_yaml ? f.rtk_latency_s : 0.0);
    return r.metrics.init_window->translation_m->norm;
  };
  FixtureOptions f;
  f.rtk_latency_s = 0.15;
  EXPECT_LT(initError(f), kInterpTolM);
  f.latency_in_sensor_yaml = false;
  EXPECT_GT(initError(f), 20 * kInterpTolM);
}

TEST(Evaluate, WithoutRunJsonPosYawUsesTheFirstSecondsAndSaysSo) {
  const hvio::test::TempDir tmp;
  FixtureOptions f;
  f.run_json = false;
  const std::string dir = fixtureDir(tmp, f);
  const EvalResult r = evaluateRun(datasetOptions(dir));
  EXPECT_FALSE(r.metrics.init_window);
  EXPECT_FALSE(r.metrics.initialized);
  const YAML::Node j = readMetrics(r);
  EXPECT_TRUE(j["init_window"].IsNull());
  EXPECT_TRUE(j["initialized"].IsNull());
  EXPECT_EQ(j["alignment"]["fit_window"].as<std::string>(), "first_10s");
  // Fitted on 0.5..10.5 s where the drift grows from 7 s: a linear fit absorbs part of it, so
  // only check the fit used 10 s of 20 Hz rows (201).
  EXPECT_EQ(j["alignment"]["fit_poses"].as<int>(), 201);
}

TEST(Evaluate, InitWindowOptionOverridesAndIsSecondsFromTheStart) {
  const hvio::test::TempDir tmp;
  FixtureOptions f;
  f.run_json = false;
  const std::string dir = fixtureDir(tmp, f);
  EvalOptions o = datasetOptions(dir);
  o.init_window = parseTimeWindow("4.5:6.5", "--init-window");  // = run.json's window
  const Metrics m = evaluateRun(o).metrics;
  ASSERT_TRUE(m.init_window);
  EXPECT_EQ(m.init_window->samples, 41u);
  EXPECT_LT(m.init_window->translation_m->norm, kInterpTolM);
  const Expected e = expectedDrift(test::kWindowStartS);
  EXPECT_NEAR(m.long_term.final_drift_m, e.final_error.norm(), kInterpTolM);
}

TEST(Evaluate, PosYawFromPositionsAlone) {
  const hvio::test::TempDir tmp;
  const std::string dir = fixtureDir(tmp);
  EvalOptions o = datasetOptions(dir);
  o.params.posyaw_min_spread_m = 0.0;  // always fit the yaw on positions
  const EvalResult r = evaluateRun(o);
  EXPECT_EQ(readMetrics(r)["alignment"]["yaw_from"].as<std::string>(), "positions");
  EXPECT_LT(r.metrics.init_window->translation_m->norm, kInterpTolM);
  const Expected e = expectedDrift(test::kWindowStartS);
  EXPECT_NEAR(r.metrics.long_term.final_drift_m, e.final_error.norm(), kInterpTolM);
}

TEST(Evaluate, HeadingErrorIsANedYawErrorOfOppositeSign) {
  const hvio::test::TempDir tmp;
  // The estimate turned 2 deg anticlockwise (about ENU up) is 2 deg less NED yaw (clockwise
  // about down), with roll and pitch untouched: R_n_b' = Rz_ned(-2 deg) R_n_b. The estimate is
  // written in the simulator's ENU, which has E's axes (tangent planes 0.2 m apart differ by
  // ~3e-8 rad), so align none keeps the rotation exact; the translation between them only moves
  // positions.
  const std::string dir = fixtureDir(tmp);
  const double delta = 2.0 * M_PI / 180.0;
  std::vector<NavState> states = test::estimateStates();
  for (NavState& s : states) {
    const double t = nsToSeconds(s.t_ns - test::kT0Ns);
    s.p_w_b = test::truthPosition(t);
    s.q_w_b = Quat(Eigen::AngleAxisd(delta, Vec3::UnitZ())) * test::truthAttitude(t);
  }
  writeStateCsv(dir + "/run/trajectory.csv", states);
  EvalOptions o = datasetOptions(dir);
  o.align = AlignMethod::kNone;
  const EvalResult r = evaluateRun(o);
  const Metrics& m = r.metrics;
  ASSERT_TRUE(m.init_window && m.init_window->euler_deg);
  EXPECT_NEAR(m.init_window->euler_deg->z(), 2.0, 1e-6);
  EXPECT_LT(m.init_window->euler_deg->x(), 1e-6);
  EXPECT_LT(m.init_window->euler_deg->y(), 1e-6);
  std::ifstream csv(r.errors_csv);
  std::string line;
  std::getline(csv, line);
  std::getline(csv, line);
  EXPECT_NEAR(std::stod(line.substr(line.find_last_of(',') + 1)), -2.0, 1e-6);  // e_yaw, signed
}

TEST(Evaluate, IgnoringTheLeverArmWouldShowUp) {
  // Guard on the fixture itself: the antenna swings by more than the tolerance, so the exact
  // init-window result above depends on applying the lever arm.
  const Vec3 a0 = test::truthAttitude(4.5) * test::kLeverArm;
  const Vec3 a1 = test::truthAttitude(29.5) * test::kLeverArm;
  EXPECT_GT((a1 - a0).norm(), 100 * kInterpTolM);
}

// Square corners with a zero-mean, zero-moment z offset: the best rigid fit is the true
// transform, leaving |d| = eps at every point, so APE = eps for se3 and sim3 (hand computation).
void writeSquarePair(const std::string& dir, double eps) {
  fs::create_directories(dir);
  const Vec3 corners[4] = {Vec3(1, 1, 0), Vec3(-1, 1, 0), Vec3(-1, -1, 0), Vec3(1, -1, 0)};
  const double sign[4] = {1, -1, 1, -1};
  const SE3 T_est_ref(Quat(Eigen::AngleAxisd(0.8, Vec3(1, 2, 3).normalized())), Vec3(5, 6, 7));
  std::ofstream ref(dir + "/ref.tum");
  std::ofstream est(dir + "/est.tum");
  ref << std::fixed << std::setprecision(9);
  est << std::fixed << std::setprecision(9);
  for (int k = 0; k < 8; ++k) {
    const double t = 100.0 + 0.1 * k;
    const Vec3 p = corners[k % 4];
    const Vec3 q = T_est_ref * (p + Vec3(0, 0, eps * sign[k % 4]));
    const Quat& qe = T_est_ref.quat();
    ref << t << ' ' << p.x() << ' ' << p.y() << ' ' << p.z() << " 0 0 0 1\n";
    est << t << ' ' << q.x() << ' ' << q.y() << ' ' << q.z() << ' ' << qe.x() << ' ' << qe.y()
        << ' ' << qe.z() << ' ' << qe.w() << '\n';
  }
}

TEST(Evaluate, Se3AndSim3ApeMatchAHandComputationOnPlainFiles) {
  const hvio::test::TempDir tmp;
  const std::string dir = tmp.path();
  writeSquarePair(dir, 0.05);
  EvalOptions o;
  o.reference_file = dir + "/ref.tum";
  o.estimate_file = dir + "/est.tum";
  o.plots = false;
  // 1e-8 m: the files hold 9 decimals.
  o.align = AlignMethod::kSe3;
  const EvalResult r = evaluateRun(o);
  EXPECT_NEAR(r.metrics.long_term.ate_m.norm, 0.05, 1e-8);
  EXPECT_NEAR(r.metrics.long_term.ate_m.z, 0.05, 1e-8);
  EXPECT_NEAR(r.metrics.long_term.ate_m.x, 0.0, 1e-8);
  const YAML::Node j = readMetrics(r);
  EXPECT_EQ(j["alignment"]["scale"].as<double>(), 1.0);
  EXPECT_EQ(j["estimate"]["time_unit"].as<std::string>(), "s");
  EXPECT_EQ(j["estimate"]["format"].as<std::string>(), "tum");
  EXPECT_EQ(j["reference"]["format"].as<std::string>(), "tum");
  EXPECT_EQ(j["reference"]["time_unit"].as<std::string>(), "s");
  EXPECT_EQ(r.out_dir, dir + "/eval");
  // sim3 shrinks the estimate: Umeyama's s = trace(D S) / var(src) = 2 / (2 + eps^2) (the
  // corners have |p|^2 = 2, the offsets add eps^2 to the variance but nothing to the
  // covariance), residual (1 - s) p - s d with p perpendicular to d, so APE^2 = 2 (1 - s)^2 + s^2
  // eps^2.
  o.align = AlignMethod::kSim3;
  const double eps = 0.05;
  const double s = 2.0 / (2.0 + eps * eps);
  const EvalResult r3 = evaluateRun(o);
  EXPECT_NEAR(readMetrics(r3)["alignment"]["scale"].as<double>(), s, 1e-8);
  EXPECT_NEAR(r3.metrics.long_term.ate_m.norm,
              std::sqrt(2.0 * (1.0 - s) * (1.0 - s) + s * s * eps * eps), 1e-8);
  EXPECT_NEAR(r3.metrics.long_term.ate_m.x, 1.0 - s, 1e-8);
  o.align = AlignMethod::kNone;  // unaligned: the 5, 6, 7 m shift dominates
  EXPECT_GT(evaluateRun(o).metrics.long_term.ate_m.norm, 5.0);
}

void expectInputError(const EvalOptions& o, const std::string& file_part,
                      const std::string& field_part) {
  try {
    evaluateRun(o);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(e.file().find(file_part), std::string::npos) << e.what();
    EXPECT_NE(e.field().find(field_part), std::string::npos) << e.what();
  }
}

std::string fileContents(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(EvaluateOutput, ThePreviousEvalFolderIsReplacedAsAWholeNeverMixed) {
  const hvio::test::TempDir tmp;
  // A NED evaluation, then an ENU one into the same folder. The files used to be renamed into
  // the old folder one by one: a table.md that cannot be replaced (here a non-empty folder of
  // that name) stopped the second evaluation after errors.csv, beside the old metrics.json.
  const std::string dir = fixtureDir(tmp);
  EvalOptions o = datasetOptions(dir);
  o.frame = EvalFrame::kNed;
  const EvalResult first = evaluateRun(o);
  fs::remove(first.table_md);
  fs::create_directories(first.table_md + "/x");
  o.frame = EvalFrame::kEnu;
  const EvalResult second = evaluateRun(o);
  EXPECT_EQ(second.out_dir, first.out_dir);
  EXPECT_EQ(readMetrics(second)["frame"].as<std::string>(), "enu");
  EXPECT_TRUE(fs::is_regular_file(second.table_md));
  // errors.csv is the ENU one: the drift is -0.01 m/s up, so e_z of the last row is negative.
  EXPECT_NEAR(lastErrorsRow(second.errors_csv)[11], -0.01 * (29.5 - test::kWindowEndS),
              kInterpTolM);
  EXPECT_FALSE(hvio::test::hasSiblingLeftovers(second.out_dir));
}

// hvio compare --collect reads the rows back from metrics.json: every metric as evaluated, exactly.
// Without plots report.html still holds table.md's numbers and the run's config; --no-report
// leaves it out.
TEST(EvaluateOutput, ReportWithoutPlotsAndNone) {
  const hvio::test::TempDir tmp;
  const std::string dir = fixtureDir(tmp);
  EvalOptions o = datasetOptions(dir);
  o.command_line = {"hvio", "eval"};
  const EvalResult r = evaluateRun(o);
  ASSERT_EQ(r.report_html, r.out_dir + "/report.html");
  const std::string html = hvio::test::readText(r.report_html);
  EXPECT_NE(html.find("<th>RMSE</th>"), std::string::npos) << html;
  EXPECT_EQ(html.find("<h2>Figures</h2>"), std::string::npos);
  EXPECT_NE(html.find("\nhvio eval</pre>"), std::string::npos);
  o.report = false;
  EXPECT_EQ(evaluateRun(o).report_html, "");
  EXPECT_FALSE(fs::exists(r.out_dir + "/report.html"));
}

TEST(EvaluateOutput, MetricsJsonReadsBackExactly) {
  const hvio::test::TempDir tmp;
  const std::string dir = fixtureDir(tmp);
  EvalOptions o = datasetOptions(dir);
  o.frame = EvalFrame::kNed;
  o.align = AlignMethod::kSe3;
  const EvalResult r = evaluateRun(o);
  const Metrics& m = r.metrics;
  const Metrics back = readMetricsJson(r.metrics_json);
  EXPECT_EQ(back.frame, EvalFrame::kNed);
  EXPECT_EQ(back.align, AlignMethod::kSe3);
  ASSERT_TRUE(m.init_window && back.init_window && m.init_window->translation_m);
  EXPECT_EQ(back.init_window->translation_m->x, m.init_window->translation_m->x);
  EXPECT_EQ(back.init_window->translation_m->norm, m.init_window->translation_m->norm);
  EXPECT_EQ(back.init_window->euler_deg.has_value(), m.init_window->euler_deg.has_value());
  EXPECT_EQ(back.init_window->samples, m.init_window->samples);
  EXPECT_EQ(back.long_term.ate_m.norm, m.long_term.ate_m.norm);
  EXPECT_EQ(back.long_term.ate_m.z, m.long_term.ate_m.z);
  EXPECT_EQ(back.long_term.max_abs_error_m, m.long_term.max_abs_error_m);
  EXPECT_EQ(back.long_term.drift_percent, m.long_term.drift_percent);
  EXPECT_EQ(back.long_term.distance_source, m.long_term.distance_source);
  ASSERT_EQ(back.long_term.rpe.size(), m.long_term.rpe.size());
  ASSERT_FALSE(m.long_term.rpe.empty());
  EXPECT_EQ(back.long_term.rpe.back().trans_rmse_m, m.long_term.rpe.back().trans_rmse_m);
  EXPECT_EQ(back.long_term.rpe.back().pairs, m.long_term.rpe.back().pairs);
  EXPECT_EQ(back.initialized, m.initialized);
  EXPECT_EQ(back.init_time_s, m.init_time_s);
  EXPECT_EQ(back.init_method, m.init_method);
  EXPECT_EQ(back.real_time_factor, m.real_time_factor);

  // A damaged file is an InputError naming the field.
  const std::string text = hvio::test::readText(r.metrics_json);
  const auto replaceOnce = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    t.replace(t.find(from), from.size(), to);
    std::ofstream(r.metrics_json) << t;
  };
  replaceOnce("\"ate_rmse_m\"", "\"ate_rmse\"");
  try {
    readMetricsJson(r.metrics_json);
    ADD_FAILURE() << "metrics.json without ate_rmse_m read";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "ate_rmse_m");
    EXPECT_EQ(e.file(), r.metrics_json);
  }
  replaceOnce("\"frame\": \"ned\"", "\"frame\": \"up\"");
  try {
    readMetricsJson(r.metrics_json);
    ADD_FAILURE() << "frame 'up' read";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "frame");
    EXPECT_GT(e.line(), 0);
  }
}

TEST(EvaluateOutput, AFailingEvaluationLeavesThePreviousEvalFolderUntouched) {
  const hvio::test::TempDir tmp;
  const std::string dir = fixtureDir(tmp);
  const EvalResult first = evaluateRun(datasetOptions(dir));
  const std::string metrics = fileContents(first.metrics_json);
  const std::string errors = fileContents(first.errors_csv);
  EvalOptions o = datasetOptions(dir);
  o.init_window = parseTimeWindow("100:200", "--init-window");  // after the data
  expectInputError(o, "--init-window", "");
  EXPECT_EQ(fileContents(first.metrics_json), metrics);
  EXPECT_EQ(fileContents(first.errors_csv), errors);
  EXPECT_TRUE(fs::exists(first.table_md));
  EXPECT_FALSE(hvio::test::hasSiblingLeftovers(first.out_dir));
}

TEST(EvaluateOutput, OnlyAnEarlierEvalFolderIsReplaced) {
  const hvio::test::TempDir tmp;
  const std::string dir = fixtureDir(tmp);
  EvalOptions o = datasetOptions(dir);
  o.out_dir = dir + "/out";
  evaluateRun(o);
  EXPECT_TRUE(fs::exists(o.out_dir + "/.hvio-eval"));
  evaluateRun(o);  // an earlier eval folder: replaced
  // Anything else that is not empty is the user's, even a metrics.json: refused before any
  // work, left as it was.
  for (const std::string name : {"metrics.json", "notes.txt"}) {
    fs::remove_all(o.out_dir);
    fs::create_directories(o.out_dir);
    std::ofstream(o.out_dir + "/" + name) << "mine";
    expectInputError(o, "out", "--out");
    EXPECT_EQ(fileContents(o.out_dir + "/" + name), "mine");
    EXPECT_FALSE(fs::exists(o.out_dir + "/errors.csv"));
  }
}

TEST(EvaluateBadInput, EmptyRun) {
  const hvio::test::TempDir tmp;
  const std::string dir = fixtureDir(tmp);
  std::ofstream(dir + "/run/trajectory.csv") << "#timestamp [ns],p_x,p_y,p_z,q_w,q_x,q_y,q_z\n";
  expectInputError(datasetOptions(dir), "trajectory.csv", "");
  EXPECT_FALSE(fs::exists(dir + "/run/eval/metrics.json"));
}

TEST(EvaluateBadInput, NoTimeOverlap) {
  const hvio::test::TempDir tmp;
  const std::string dir = fixtureDir(tmp);
  std::vector<NavState> late = test::estimateStates();
  for (NavState& s : late) s.t_ns += secondsToNs(1000.0);
  writeStateCsv(dir + "/run/trajectory.csv", late);
  expectInputError(datasetOptions(dir), "trajectory.csv", "timestamp");
}

TEST(EvaluateBadInput, NonFiniteRow) {
  const hvio::test::TempDir tmp;
  const std::string dir = fixtureDir(tmp);
  std::ofstream(dir + "/run/trajectory.csv", std::ios::app)
      << "2000000000000000,1,inf,0,1,0,0,0,0,0,0,0,0,0,0,0,0\n";
  try {
    evaluateRun(datasetOptions(dir));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 583);  // header + 581 rows + the bad one
    EXPECT_NE(e.field().find("column 3"), std::string::npos) << e.what();
  }
}

TEST(EvaluateBadInput, MissingFilesAndFolders) {
  const hvio::test::TempDir tmp;
  const std::string dir = fixtureDir(tmp);
  EvalOptions o = datasetOptions(dir);
  o.run_dir = dir + "/no_such_run";
  expectInputError(o, "no_such_run", "--run");
  o.run_dir = dir + "/" + std::string(5000, 'r');  // a name the file system refuses
  expectInputError(o, "rrrr", "--run");
  fs::remove(dir + "/run/trajectory.csv");
  expectInputError(datasetOptions(dir), "run", "trajectory.csv");
  o = datasetOptions(dir);
  o.dataset_dir = dir + "/no_such_dataset";
  expectInputError(o, "no_such_dataset", "");
  fs::remove_all(dir + "/dataset/mav0/rtk0");
  fs::remove_all(dir + "/dataset/mav0/state_groundtruth_estimate0");
  test::writeFixture(dir + "/other");
  o = datasetOptions(dir);
  o.run_dir = dir + "/other/run";
  expectInputError(o, "mav0", "rtk0");
  EvalOptions files;
  files.reference_file = dir + "/missing_ref.tum";
  files.estimate_file = dir + "/other/run/trajectory.csv";
  expectInputError(files, "missing_ref.tum", "");
  files.reference_file.clear();
  expectInputError(files, "--reference", "");
  expectInputError(EvalOptions{}, "--dataset", "");
}

// Damaged inputs of hvio eval (tests/mutate.h): each evaluates or is rejected with an
// InputError naming a file.
TEST(EvaluateBadInput, DamagedInputsEvaluateOrAreRejected) {
  const hvio::test::TempDir tmp;
  const std::string dir = fixtureDir(tmp);
  uint64_t seed = 20;
  for (const char* file : {"/run/run.json", "/run/trajectory.csv", "/dataset/mav0/rtk0/data.csv"}) {
    const hvio::test::MutationOutcome outcome = hvio::test::mutateAndConsume(
        dir + file, seed++, 100, [&] { evaluateRun(datasetOptions(dir)); });
    EXPECT_GT(outcome.rejected, 0) << file;
  }
}

TEST(EvaluateBadInput, BadRunJson) {
  const hvio::test::TempDir tmp;
  const std::string dir = fixtureDir(tmp);
  const std::string run_json = dir + "/run/run.json";
  std::ofstream(run_json) << "{\"init\": {\"success\": \"maybe\"}}\n";
  expectInputError(datasetOptions(dir), "run.json", "init.success");
  std::ofstream(run_json) << "[1, 2]\n";
  expectInputError(datasetOptions(dir), "run.json", "");
  std::ofstream(run_json) << "{\"init\": {\n";
  expectInputError(datasetOptions(dir), "run.json", "");
  std::ofstream(run_json) << "{\"init\": {\"success\": true, \"window_t_start_ns\": 5, "
                             "\"window_t_end_ns\": 4}}\n";
  expectInputError(datasetOptions(dir), "run.json", "init.window_t_end_ns");
  // Nulls are what the estimator writes when initialization failed: not an error.
  std::ofstream(run_json) << "{\"init\": {\"success\": false, \"t_ns\": null, "
                             "\"window_t_start_ns\": null, \"window_t_end_ns\": null}}\n";
  const Metrics m = evaluateRun(datasetOptions(dir)).metrics;
  EXPECT_FALSE(m.init_window);
  EXPECT_EQ(m.initialized, std::optional<bool>(false));
  EXPECT_FALSE(m.init_time_s);
}

TEST(EvaluateBadInput, UnwritableOutputFolder) {
  const hvio::test::TempDir tmp;
  const std::string dir = fixtureDir(tmp);
  std::ofstream(dir + "/a_file") << "x";
  EvalOptions o = datasetOptions(dir);
  o.out_dir = dir + "/a_file/eval";
  expectInputError(o, "a_file", "--out");
}

TEST(EvaluateBadInput, TooFewPosesForUmeyama) {
  const hvio::test::TempDir tmp;
  const std::string dir = tmp.path();
  fs::create_directories(dir);
  std::ofstream(dir + "/ref.tum") << "1.0 0 0 0 0 0 0 1\n2.0 1 0 0 0 0 0 1\n";
  std::ofstream(dir + "/est.tum") << "1.0 0 0 0 0 0 0 1\n2.0 1 0 0 0 0 0 1\n";
  EvalOptions o;
  o.reference_file = dir + "/ref.tum";
  o.estimate_file = dir + "/est.tum";
  o.plots = false;
  o.align = AlignMethod::kSe3;
  expectInputError(o, "est.tum", "--align");
  o.align = AlignMethod::kNone;  // nothing to fit: two poses are enough
  EXPECT_NEAR(evaluateRun(o).metrics.long_term.ate_m.norm, 0.0, 1e-12);
}

TEST(EvaluateBadInput, GroundTruthAndRtkWithoutCommonTime) {
  const hvio::test::TempDir tmp;
  const std::string dir = fixtureDir(tmp);
  std::vector<NavState> gt = test::truthStates(200.0);
  for (NavState& s : gt) s.t_ns += secondsToNs(100.0);
  writeStateCsv(dir + "/dataset/mav0/state_groundtruth_estimate0/data.csv", gt);
  expectInputError(datasetOptions(dir), "state_groundtruth_estimate0", "timestamp");
}

TEST(EvaluateBadInput, BadInitWindow) {
  const hvio::test::TempDir tmp;
  for (const std::string text : {"5:3", "a:b", "5", "-1:2", "1:2x", ":", "1:1", "nan:3"}) {
    try {
      parseTimeWindow(text, "--init-window");
      FAIL() << "accepted '" << text << "'";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "--init-window");
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  }
  const TimeWindow w = parseTimeWindow("0:2.5", "--init-window");
  EXPECT_EQ(w.t_start_s, 0.0);
  EXPECT_EQ(w.t_end_s, 2.5);
  // A window after the data leaves nothing to evaluate.
  const std::string dir = fixtureDir(tmp);
  EvalOptions o = datasetOptions(dir);
  o.init_window = parseTimeWindow("100:200", "--init-window");
  expectInputError(o, "--init-window", "");
}

TEST(EvaluatePlots, MissingPythonIsAWarningAndEverythingElseIsWritten) {
  const hvio::test::TempDir tmp;
  const std::string dir = fixtureDir(tmp);
  EvalOptions o = datasetOptions(dir);
  o.plots = true;
  o.plot.python = "/no/such/python3";
  const EvalResult r = evaluateRun(o);
  EXPECT_TRUE(r.plots.files.empty());
  EXPECT_NE(r.plots.warning.find("/no/such/python3 not found"), std::string::npos);
  EXPECT_TRUE(fs::exists(r.metrics_json));
  EXPECT_TRUE(fs::exists(r.table_md));
}

TEST(EvaluatePlots, PythonWithoutMatplotlibIsAWarning) {
  const hvio::test::TempDir tmp;
  const std::string dir = fixtureDir(tmp);
  fs::create_directories(dir + "/bin");
  // An interpreter that fails every import, like the pyenv python3 first on PATH here.
  std::ofstream(dir + "/bin/python3") << "#!/bin/sh\nexit 1\n";
  fs::permissions(dir + "/bin/python3", fs::perms::owner_all);
  EvalOptions o = datasetOptions(dir);
  o.plots = true;
  o.plot.python = dir + "/bin/python3";
  const EvalResult r = evaluateRun(o);
  EXPECT_TRUE(r.plots.files.empty());
  EXPECT_NE(r.plots.warning.find("cannot import matplotlib"), std::string::npos);
}

TEST(EvaluatePlots, MissingOrFailingScriptIsAWarning) {
  const hvio::test::TempDir tmp;
  const std::string dir = fixtureDir(tmp);
  EvalOptions o = datasetOptions(dir);
  o.plots = true;
  o.plot.script = dir + "/no_such_plot.py";
  EXPECT_NE(evaluateRun(o).plots.warning.find("no_such_plot.py not found"), std::string::npos);
  std::ofstream(dir + "/failing.py") << "import sys\nsys.exit(3)\n";
  o.plot.script = dir + "/failing.py";
  const EvalResult r = evaluateRun(o);
  EXPECT_NE(r.plots.warning.find("exited with 3"), std::string::npos) << r.plots.warning;
  EXPECT_TRUE(r.plots.files.empty());
  EXPECT_TRUE(fs::exists(r.metrics_json));
}

TEST(EvaluatePlots, DebianPythonDrawsEveryFigure) {
  const hvio::test::TempDir tmp;
  const std::string dir = fixtureDir(tmp);
  EvalOptions o = datasetOptions(dir);
  o.plots = true;
  o.plot.script = HVIO_PLOT_SCRIPT;  // beside build/hvio; this test runs from build/tests/eval
  const EvalResult r = evaluateRun(o);
  EXPECT_EQ(r.plots.warning, "");
  std::vector<std::string> names;
  for (const std::string& p : r.plots.files) names.push_back(fs::path(p).filename().string());
  EXPECT_EQ(names, (std::vector<std::string>{"errors_init_window.png", "errors_position.png",
                                             "homography_indicator.png", "pixel_deviation.png",
                                             "trajectory_side.png", "trajectory_top.png"}));
}

// Every figure in every format asked for: a PNG, a PDF and an SVG of each; and only those asked.
TEST(EvaluatePlots, EveryFigureInEveryFormatAskedFor) {
  const hvio::test::TempDir tmp;
  const std::string dir = fixtureDir(tmp);
  EvalOptions o = datasetOptions(dir);
  o.plots = true;
  o.plot.script = HVIO_PLOT_SCRIPT;
  o.plot.formats = {"svg", "pdf"};
  const EvalResult r = evaluateRun(o);
  EXPECT_EQ(r.plots.warning, "");
  size_t pdf = 0, svg = 0;
  for (const std::string& p : r.plots.files) {
    const std::string ext = fs::path(p).extension().string();
    pdf += ext == ".pdf";
    svg += ext == ".svg";
    EXPECT_NE(ext, ".png") << p;
    const std::string head = hvio::test::readText(p).substr(0, 5);
    EXPECT_EQ(head, ext == ".pdf" ? "%PDF-" : "<?xml") << p;
  }
  EXPECT_EQ(pdf, 6u);
  EXPECT_EQ(svg, 6u);
  EXPECT_FALSE(fs::exists(r.out_dir + "/errors_position.png"));
  // report.html embeds the SVGs, every one of them, and table.md's numbers.
  const std::string html = hvio::test::readText(r.report_html);
  size_t embedded = 0;
  for (size_t at = html.find("data:image/svg+xml,"); at != std::string::npos;
       at = html.find("data:image/svg+xml,", at + 1)) {
    ++embedded;
  }
  EXPECT_EQ(embedded, 6u);
  EXPECT_NE(html.find("<h2>Evaluation</h2>"), std::string::npos);

  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{"bmp"}, std::vector<std::string>{"png", "png"},
        std::vector<std::string>{}}) {
    o.plot.formats = bad;
    try {
      evaluateRun(o);
      ADD_FAILURE() << "plot formats accepted: " << bad.size();
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "--plot-format");
    }
  }
}

// The script beside the executable (the build tree), else in ../share/hvio (an install), else the
// one beside for the warning; the build puts it beside hvio.
TEST(EvaluatePlots, TheScriptIsFoundBesideTheExecutableOrInstalled) {
  const hvio::test::TempDir tmp;
  const std::string dir = fixtureDir(tmp);
  fs::create_directories(dir + "/bin");
  fs::create_directories(dir + "/share/hvio");
  EXPECT_EQ(findPlotScript(dir + "/bin/hvio"), dir + "/bin/plot.py");
  std::ofstream(dir + "/share/hvio/plot.py") << "\n";
  EXPECT_EQ(findPlotScript(dir + "/bin/hvio"), dir + "/share/hvio/plot.py");
  std::ofstream(dir + "/bin/plot.py") << "\n";
  EXPECT_EQ(findPlotScript(dir + "/bin/hvio"), dir + "/bin/plot.py");
  EXPECT_EQ(findPlotScript(HVIO_EXE), HVIO_PLOT_SCRIPT);
  EXPECT_TRUE(fs::exists(HVIO_PLOT_SCRIPT));
}

}  // namespace
}  // namespace hvio::eval
