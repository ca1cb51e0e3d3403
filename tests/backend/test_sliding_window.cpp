// SlidingWindow's contract on bad use, and its slide on a window without features: the IMU
// factors alone keep a resting rig at rest, and the window keeps window_size frames.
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

std::vector<init::WindowFrame> restingWindow(int n, const imu::ImuBuffer& imu) {
  std::vector<init::WindowFrame> w(n);
  for (int k = 0; k < n; ++k) {
    w[k].t_ns = kT0 + k * kFrameNs;
    w[k].state.t_ns = w[k].t_ns;
    w[k].features.stats.keyframe = true;
    if (k > 0) {
      w[k].imu_from_previous = std::make_shared<imu::Preintegration>(
          imu.integrate(w[k - 1].t_ns, w[k].t_ns, imu::ImuBias(), ImuCalibration()));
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

}  // namespace
}  // namespace hvio::backend
