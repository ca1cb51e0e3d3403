// SlidingWindow's contract on bad use, its slide on a window without features (the IMU factors
// alone keep a resting rig at rest, the window keeps window_size frames), and the pixel
// deviations it weights one feature with, against their closed forms.
#include <cmath>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "backend/sliding_window.h"
#include "core/time.h"

namespace hvio::backend {
namespace {

constexpr double kG = 9.81;
constexpr int64_t kT0 = 1'000'000'000'000;
constexpr int64_t kFrameNs = 50'000'000;  // 20 Hz
constexpr int64_t kImuNs = 5'000'000;     // 200 Hz

Calibration calibration() {
  Calibration c;
  const CameraModel model(640, 400, Vec4(400, 400, 320, 200), DistortionModel::kNone, Vec4::Zero());
  c.cam0.model = model;
  c.cam1.model = model;
  c.cam1.T_b_c = SE3(Quat::Identity(), Vec3(0.1, 0, 0));
  return c;
}

// A rig at rest, level: the accelerometer reads +g up.
imu::ImuBuffer restingImu(int64_t t_end_ns) {
  imu::ImuBuffer b;
  for (int64_t t = kT0; t <= t_end_ns; t += kImuNs) b.add({t, Vec3::Zero(), Vec3(0, 0, kG)});
  return b;
}

// n keyframes from kT0 on, at the origin and at rest but for the rotation the gyro integrates
// (none for restingImu()).
std::vector<init::WindowFrame> restingWindow(int n, const imu::ImuBuffer& imu) {
  std::vector<init::WindowFrame> w(n);
  for (int k = 0; k < n; ++k) {
    w[k].t_ns = kT0 + k * kFrameNs;
    w[k].state.t_ns = w[k].t_ns;
    w[k].features.stats.keyframe = true;
    if (k > 0) {
      w[k].imu_from_previous = std::make_shared<imu::Preintegration>(
          imu.integrate(w[k - 1].t_ns, w[k].t_ns, imu::ImuBias(), ImuCalibration()));
      w[k].state.q_w_b = w[k - 1].state.q_w_b * w[k].imu_from_previous->deltaQ();
    }
  }
  return w;
}

TEST(SlidingWindow, RejectsBadUse) {
  const imu::ImuBuffer imu = restingImu(kT0 + 2'000'000'000);
  SlidingWindow vio(BackendParams(), PixelDeviationParams(), calibration(), Vec3(0, 0, -kG));
  EXPECT_THROW(vio.oldestTimeNs(), std::logic_error);
  EXPECT_THROW(vio.addFrame(kT0, frontend::FrameFeatures(), imu), std::logic_error);
  EXPECT_THROW(vio.initialize(restingWindow(1, imu)), std::invalid_argument);
  auto unordered = restingWindow(3, imu);
  std::swap(unordered[1].t_ns, unordered[2].t_ns);
  EXPECT_THROW(vio.initialize(unordered), std::invalid_argument);
  auto missing = restingWindow(3, imu);
  missing[2].imu_from_previous.reset();
  EXPECT_THROW(vio.initialize(missing), std::invalid_argument);
  vio.initialize(restingWindow(3, imu));
  EXPECT_EQ(vio.oldestTimeNs(), kT0);
  EXPECT_THROW(vio.addFrame(kT0 + 2 * kFrameNs, frontend::FrameFeatures(), imu),
               std::invalid_argument);
}

TEST(SlidingWindow, RestsOnImuAloneAndSlides) {
  const BackendParams params;
  const imu::ImuBuffer imu = restingImu(kT0 + 4'000'000'000);
  SlidingWindow vio(params, PixelDeviationParams(), calibration(), Vec3(0, 0, -kG));
  vio.initialize(restingWindow(params.window_size, imu));
  frontend::FrameFeatures keyframe;
  keyframe.stats.keyframe = true;
  NavState s;
  for (int k = params.window_size; k < params.window_size + 30; ++k) {
    s = vio.addFrame(kT0 + k * kFrameNs, keyframe, imu);
  }
  // Exact IMU data at rest: only the solver's tolerance (1e-6 relative cost) remains.
  EXPECT_LT(s.p_w_b.norm(), 1e-6);
  EXPECT_LT(s.v_w_b.norm(), 1e-6);
  EXPECT_EQ(static_cast<int>(vio.states().size()), params.window_size);
  EXPECT_EQ(vio.oldestTimeNs(), kT0 + 30 * kFrameNs);
  EXPECT_TRUE(vio.lastSolve().has_prior);

  // A non-keyframe newest frame is dropped at the next frame: the window keeps its size and
  // its oldest frame.
  frontend::FrameFeatures other;
  vio.addFrame(kT0 + (params.window_size + 30) * kFrameNs, other, imu);
  vio.addFrame(kT0 + (params.window_size + 31) * kFrameNs, keyframe, imu);
  EXPECT_EQ(static_cast<int>(vio.states().size()), params.window_size);
  EXPECT_EQ(vio.oldestTimeNs(), kT0 + 31 * kFrameNs);
}

// Still frames are held to the window frame before them only if every frame between was still:
// a rig that moves 0.1 m between two still spells, the moving frames dropped as non-keyframes,
// keeps the IMU's 0.1 m instead of being pinned back to the first spell (1 mm hold).
TEST(SlidingWindow, PositionHoldNeedsEveryFrameBetweenStill) {
  const BackendParams params;
  const int64_t t_move = kT0 + params.window_size * kFrameNs;  // 0.4 m/s^2, then -0.4, 0.5 s each
  imu::ImuBuffer imu;
  for (int64_t t = kT0; t <= t_move + 2'000'000'000; t += kImuNs) {
    const double ax = t < t_move                   ? 0.0
                      : t < t_move + 500'000'000   ? 0.4
                      : t < t_move + 1'000'000'000 ? -0.4
                                                   : 0.0;
    imu.add({t, Vec3::Zero(), Vec3(ax, 0, kG)});
  }
  const init::Stillness still{0.01, 0.001, true};
  std::vector<init::WindowFrame> window = restingWindow(params.window_size, imu);
  for (init::WindowFrame& w : window) w.still = still;
  SlidingWindow vio(params, PixelDeviationParams(), calibration(), Vec3(0, 0, -kG));
  vio.initialize(window);
  NavState s;
  int64_t t_ns = window.back().t_ns;
  for (int k = 0; k < 20; ++k) s = vio.addFrame(t_ns += kFrameNs, frontend::FrameFeatures(), imu);
  for (int k = 0; k < 10; ++k) {
    s = vio.addFrame(t_ns += kFrameNs, frontend::FrameFeatures(), imu, still);
  }
  EXPECT_NEAR(s.p_w_b.x(), 0.1, 0.005);
  EXPECT_LT(s.v_w_b.norm(), 0.005);
}

constexpr double kF = 400.0;  // calibration()'s focal length, px

// The observation of the point p_c (left camera of a resting rig at the origin, as every frame
// of these windows) with image offsets in pixels.
frontend::FeatureObservation observationOf(int64_t id, const Vec3& p_c, const Vec2& left_px,
                                           const Vec2& right_px) {
  frontend::FeatureObservation o;
  o.id = id;
  o.xy = p_c.head<2>() / p_c.z() + left_px / kF;
  const Vec3 p_c1 = p_c - calibration().cam1.T_b_c.translation();
  o.right = frontend::RightObservation();
  o.right->xy = p_c1.head<2>() / p_c1.z() + right_px / kF;
  return o;
}

// One feature at (0.2, -0.1, 2) m seen in every frame of a resting window with the image
// offsets below (pixels), then in one added frame without offset; the stats of that solve.
struct OneFeature {
  double right_anchor_dy_px = 0.3;  // off the epipolar line: type 1's deviation
  // Left and right offsets of the later window frames.
  std::vector<std::pair<Vec2, Vec2>> later_px = {{Vec2(1.0, 0.0), Vec2::Zero()},
                                                 {Vec2(0.0, 2.0), Vec2(0.5, 0.0)}};

  SolveStats solve(PixelDeviationMode mode) const {
    const Vec3 p_c(0.2, -0.1, 2.0);
    const imu::ImuBuffer imu = restingImu(kT0 + 2'000'000'000);
    PixelDeviationParams pixel_deviation;
    pixel_deviation.mode = mode;
    SlidingWindow vio(BackendParams(), pixel_deviation, calibration(), Vec3(0, 0, -kG));
    auto window = restingWindow(static_cast<int>(later_px.size()) + 1, imu);
    window[0].features.features = {
        observationOf(7, p_c, Vec2::Zero(), Vec2(0.0, right_anchor_dy_px))};
    for (size_t k = 0; k < later_px.size(); ++k) {
      window[k + 1].features.features = {
          observationOf(7, p_c, later_px[k].first, later_px[k].second)};
    }
    vio.initialize(window);
    frontend::FrameFeatures added;
    added.stats.keyframe = true;
    added.features = {observationOf(7, p_c, Vec2::Zero(), Vec2::Zero())};
    vio.addFrame(window.back().t_ns + kFrameNs, added, imu);
    return vio.lastSolve();
  }
};

TEST(SlidingWindow, PredictedDeviationIsItsClosedForm) {
  const OneFeature feature;
  const SolveStats stats = feature.solve(PixelDeviationMode::kPredicted);
  ASSERT_EQ(stats.features, 1);
  EXPECT_EQ(stats.stereo_residuals, 1);
  EXPECT_EQ(stats.temporal_residuals, 6);  // left and right of three later frames
  const double tracker_px = PixelDeviationParams().tracker_px;
  // Type 1: the distance to the epipolar line (eq. 17) and the tracker's noise in quadrature.
  EXPECT_NEAR(stats.median_stereo_sigma_px, std::hypot(0.3, tracker_px), 1e-9);
  // Type 2: the offsets from where the resting states put the point (the added frame's state is
  // the IMU prediction), pooled as their root mean square, and the tracker's noise.
  const double mean_sq_px2 = (1.0 + 0.0 + 4.0 + 0.25 + 0.0 + 0.0) / 6.0;
  EXPECT_NEAR(stats.median_temporal_sigma_px, std::sqrt(mean_sq_px2 + tracker_px * tracker_px),
              1e-9);
}

TEST(SlidingWindow, DynamicDeviationIsEquations17And20) {
  const OneFeature feature;
  const SolveStats stats = feature.solve(PixelDeviationMode::kDynamic);
  ASSERT_EQ(stats.features, 1);
  const BackendParams params;
  // Type 1 below the floor; type 2 from the anchor to the next frame only (eq. 19 at rest: no
  // motion), whose offset is 1 px.
  EXPECT_EQ(stats.median_stereo_sigma_px, params.min_sigma_px);
  EXPECT_NEAR(stats.median_temporal_sigma_px, 1.0, 1e-9);
}

// Eq. 19's rate is the gyro's mean over the interval it predicts: here the rig rests until
// frame 1, then turns about z at 1 rad/s; the feature skips frame 1, so its prediction runs from
// frame 0 to frame 2 and the mean rate is the angle of that span over its 100 ms.
TEST(SlidingWindow, DynamicDeviationTakesTheRateOfThePredictedInterval) {
  constexpr double kRateRadps = 1.0;
  const int64_t t1 = kT0 + kFrameNs;
  imu::ImuBuffer imu;
  for (int64_t t = kT0; t <= kT0 + 2'000'000'000; t += kImuNs) {
    imu.add({t, Vec3(0, 0, t > t1 ? kRateRadps : 0.0), Vec3(0, 0, kG)});
  }
  std::vector<init::WindowFrame> window = restingWindow(3, imu);
  // The mid-point rule: the first sample interval after t1 integrates half the rate.
  const double angle_rad = kRateRadps * (1e-9 * kFrameNs - 0.5e-9 * kImuNs);
  const Vec3 p_c(0.5, 0.2, 2.0);
  const Vec3 p_c2 = Quat(Eigen::AngleAxisd(angle_rad, Vec3::UnitZ())).conjugate() * p_c;
  const Vec2 offset_px(2.0, 0.0);
  window[0].features.features = {observationOf(7, p_c, Vec2::Zero(), Vec2::Zero())};
  window[2].features.features = {observationOf(7, p_c2, offset_px, Vec2::Zero())};
  PixelDeviationParams dynamic;
  dynamic.mode = PixelDeviationMode::kDynamic;
  SlidingWindow vio(BackendParams(), dynamic, calibration(), Vec3(0, 0, -kG));
  vio.initialize(window);
  frontend::FrameFeatures added;
  added.stats.keyframe = true;
  vio.addFrame(window[2].t_ns + kFrameNs, added, imu);
  // Eq. 18-20 by hand: no translation, the mean rate about z over the 100 ms from frame 0.
  const double dt_s = 2e-9 * kFrameNs;
  const Vec3 w_c(0, 0, angle_rad / dt_s);
  const Vec3 v_c = -w_c.cross(p_c);
  const Vec2 v_xy((v_c.x() - p_c.x() / p_c.z() * v_c.z()) / p_c.z(),
                  (v_c.y() - p_c.y() / p_c.z() * v_c.z()) / p_c.z());
  const Vec2 predicted = p_c.head<2>() / p_c.z() + v_xy * dt_s;
  const Vec2 measured = p_c2.head<2>() / p_c2.z() + offset_px / kF;
  const double expected_px = kF * (predicted - measured).norm();
  ASSERT_GT(expected_px, 1.0);  // above the floor, and unlike the rate of another interval
  EXPECT_NEAR(vio.lastSolve().median_temporal_sigma_px, expected_px, 1e-6);
}

TEST(SlidingWindow, WholeFeatureOutlierIsRemovedAndStaysRemoved) {
  BackendParams params;
  params.feature_outlier_px = 3.0;
  const imu::ImuBuffer imu = restingImu(kT0 + 2'000'000'000);
  SlidingWindow vio(params, PixelDeviationParams(), calibration(), Vec3(0, 0, -kG));
  // Five points that agree with the resting states, and feature 99, which moves 8 px in every
  // later frame: a rig at rest explains no such motion.
  const auto frame = [](bool outlier_moved) {
    frontend::FrameFeatures f;
    f.stats.keyframe = true;
    for (int k = 0; k < 5; ++k) {
      f.features.push_back(observationOf(k, Vec3(-0.4 + 0.2 * k, 0.1 * k - 0.2, 2.0 + 0.1 * k),
                                         Vec2::Zero(), Vec2::Zero()));
    }
    const Vec2 offset_px = outlier_moved ? Vec2(8.0, 0.0) : Vec2::Zero();
    f.features.push_back(observationOf(99, Vec3(0.1, 0.1, 2.0), offset_px, offset_px));
    return f;
  };
  auto window = restingWindow(3, imu);
  for (size_t k = 0; k < window.size(); ++k) window[k].features = frame(k > 0);
  vio.initialize(window);
  int64_t t_ns = window.back().t_ns;
  vio.addFrame(t_ns += kFrameNs, frame(true), imu);
  EXPECT_EQ(vio.lastSolve().features, 6);
  EXPECT_EQ(vio.lastSolve().features_removed, 1);
  // Still tracked, now where the states put it: it does not come back.
  for (int k = 0; k < 3; ++k) {
    vio.addFrame(t_ns += kFrameNs, frame(false), imu);
    EXPECT_EQ(vio.lastSolve().features, 5);
    EXPECT_EQ(vio.lastSolve().features_removed, 0);
  }
}

}  // namespace
}  // namespace hvio::backend
