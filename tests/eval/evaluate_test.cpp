#include "eval/evaluate.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <yaml-cpp/yaml.h>

#include "core/error.h"
#include "eval/fixture.h"

namespace hvio::eval {
namespace {
namespace fs = std::filesystem;
using test::FixtureOptions;

// RTK is interpolated linearly between 10 Hz fixes of a curved path: the chord error is at most
// |a| dt^2 / 8 = 0.2 m/s^2 * 0.01 s^2 / 8 = 2.5e-4 m (plus the lever arm swinging at 0.05 rad/s:
// 0.2 m * (0.005 rad)^2 / 8, negligible). 1e-3 m bounds it with margin.
constexpr double kInterpTolM = 1e-3;

std::string testDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return (fs::temp_directory_path() / (std::string("hvio_eval_") + info->name())).string();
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
  const std::string dir = testDir();
  test::writeFixture(dir);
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
  // Interpolation errors are sagittas, across the path: second order in the length.
  EXPECT_NEAR(m.long_term.distance_m, distance, 1e-3 * distance);
  ASSERT_TRUE(m.long_term.drift_percent);
  EXPECT_NEAR(*m.long_term.drift_percent,
              100.0 * m.long_term.final_drift_m / m.long_term.distance_m, 1e-9);
  EXPECT_TRUE(m.initialized.value_or(false));
  EXPECT_NEAR(m.init_time_s.value_or(-1.0), 6.5, 1e-9);
  EXPECT_NEAR(m.real_time_factor.value_or(-1.0), 1.5, 1e-12);
  EXPECT_TRUE(fs::exists(r.metrics_json));
  EXPECT_TRUE(fs::exists(r.errors_csv));
  EXPECT_TRUE(fs::exists(r.table_md));
}
}  // namespace
}  // namespace hvio::eval
