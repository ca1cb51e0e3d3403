// Both initializers end to end on simulated take-offs (lib/sim): the front end over every
// frame, the IMU-only phase as lib/estimator runs it (static alignment on the first second,
// then dead reckoning), the window of the first ten keyframes after the IMU-only height reached
// start_height_m, and the initialized states against the simulator's truth expressed in the
// IMU-only world (the truth moved to the alignment's origin and rotated by its yaw, so that
// the alignment's tilt and the dead-reckoning drift show as error, as they do in a run).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "core/time.h"
#include "frontend/feature_tracker.h"
#include "imu/imu_buffer.h"
#include "imu/propagation.h"
#include "imu/static_alignment.h"
#include "init/initializer.h"
#include "init/motion_field.h"
#include "io/asl_files.h"
#include "io/asl_reader.h"
#include "sim_dataset.h"
#include "test_utils.h"

namespace hvio::init {
namespace {

constexpr size_t kWindowSize = 10;

struct SimWindow {
  Calibration calib;
  std::vector<WindowFrame> window;
  std::vector<NavState> truth;  // per window frame, in the IMU-only world
  int64_t t0_ns = 0;            // first IMU sample
  double ground_z_m = 0.0;      // the plane z = 0 of helipad and asphalt, in that world
};

SimWindow buildWindow(const test::TempDir& tmp, const std::string& scenario,
                      const std::string& scene, double duration_s) {
  const std::string dir = tmp / scenario;
  test::simulateDataset("configs/sim/" + scenario + ".yaml",
                        {"duration_s=" + std::to_string(duration_s), "seed=3", "scene=" + scene},
                        dir);

  AslDataset dataset(dir);
  SimWindow out;
  out.calib = dataset.calibration();
  frontend::FeatureTracker tracker(frontend::FrontendParams(), out.calib);
  std::vector<ImuSample> imu;
  std::vector<frontend::FrameFeatures> keyframes;
  while (auto m = dataset.next()) {
    if (const auto* s = std::get_if<ImuSample>(&*m)) imu.push_back(*s);
    if (const auto* frame = std::get_if<StereoFrame>(&*m)) {
      frontend::FrameFeatures features = tracker.process(*frame);
      if (features.stats.keyframe) keyframes.push_back(std::move(features));
    }
  }
  // IMU-only phase (lib/estimator/imu_only_phase.cpp): every camera time is an IMU time.
  const imu::ImuParams imu_params;
  imu::StaticAligner aligner(imu_params);
  size_t n = 0;
  while (!aligner.add(imu[n])) ++n;
  const imu::StaticAlignment alignment = aligner.align();
  imu::ImuPropagator propagator(alignment.state, imu.front(), Vec3(0, 0, -imu_params.gravity_mps2));
  out.t0_ns = imu.front().t_ns;
  const int64_t frame_period_ns = std::llround(1e9 / out.calib.cam0.rate_hz);
  imu::ImuBuffer buffer;
  buffer.add(imu.front());
  std::map<int64_t, NavState> imu_only{{imu.front().t_ns, propagator.state()}};
  for (size_t k = 1; k < imu.size(); ++k) {
    propagator.propagate(imu[k]);
    buffer.add(imu[k]);
    imu_only[imu[k].t_ns] = propagator.state();
  }
  std::map<int64_t, NavState> truth;
  for (const NavState& s : readStateCsv(dataset.layout().groundTruth() + "/data.csv").states) {
    truth[s.t_ns] = s;
  }
  const NavState& truth0 = truth.at(imu.front().t_ns);
  out.ground_z_m = -truth0.p_w_b.z();
  const Mat3 M =
      alignment.state.q_w_b.toRotationMatrix() * truth0.q_w_b.toRotationMatrix().transpose();
  const Quat q_yaw(Eigen::AngleAxisd(std::atan2(M(1, 0), M(0, 0)), Vec3::UnitZ()));
  for (const frontend::FrameFeatures& kf : keyframes) {
    const NavState& state = imu_only.at(kf.t_ns);
    if (out.window.empty() && state.p_w_b.z() < InitParams().start_height_m) continue;
    WindowFrame f;
    f.t_ns = kf.t_ns;
    f.features = kf;
    f.state = state;
    // The frame interval the front end's velocity is a backward difference over.
    const imu::ImuBias bias{state.bias_gyro_radps, state.bias_accel_mps2};
    f.imu_over_feature_interval = std::make_shared<imu::Preintegration>(
        buffer.integrate(kf.t_ns - frame_period_ns, kf.t_ns, bias, out.calib.imu));
    if (!out.window.empty()) {
      f.imu_from_previous = std::make_shared<imu::Preintegration>(
          buffer.integrate(out.window.back().t_ns, kf.t_ns, bias, out.calib.imu));
    }
    out.window.push_back(f);
    NavState t = truth.at(kf.t_ns);
    t.p_w_b = q_yaw * (t.p_w_b - truth0.p_w_b);
    t.q_w_b = q_yaw * t.q_w_b;
    t.v_w_b = q_yaw * t.v_w_b;
    out.truth.push_back(t);
    if (out.window.size() == kWindowSize) break;
  }
  return out;
}

struct Rmse {
  double position_m = 0.0;
  double relative_position_m = 0.0;  // of p_k - p_0: the visual chain without frame 0's drift
  double velocity_mps = 0.0;
  double rotation_deg = 0.0;
  double max_pair_rotation_deg = 0.0;  // worst relative rotation error of consecutive frames
};

Rmse rmse(const std::vector<NavState>& estimate, const std::vector<NavState>& truth) {
  Rmse r;
  const Vec3 offset0 = estimate[0].p_w_b - truth[0].p_w_b;
  for (size_t k = 0; k < truth.size(); ++k) {
    const Vec3 dp = estimate[k].p_w_b - truth[k].p_w_b;
    r.position_m += dp.squaredNorm();
    r.relative_position_m += (dp - offset0).squaredNorm();
    r.velocity_mps += (estimate[k].v_w_b - truth[k].v_w_b).squaredNorm();
    r.rotation_deg += logQuat(estimate[k].q_w_b.conjugate() * truth[k].q_w_b).squaredNorm();
    if (k == 0) continue;
    const Quat q_est = estimate[k - 1].q_w_b.conjugate() * estimate[k].q_w_b;
    const Quat q_true = truth[k - 1].q_w_b.conjugate() * truth[k].q_w_b;
    r.max_pair_rotation_deg = std::max(r.max_pair_rotation_deg,
                                       logQuat(q_est.conjugate() * q_true).norm() * 180.0 / M_PI);
  }
  const double n = static_cast<double>(truth.size());
  r.position_m = std::sqrt(r.position_m / n);
  r.relative_position_m = std::sqrt(r.relative_position_m / n);
  r.velocity_mps = std::sqrt(r.velocity_mps / n);
  r.rotation_deg = std::sqrt(r.rotation_deg / n) * 180.0 / M_PI;
  return r;
}

void print(const char* name, const std::string& label, const Rmse& r) {
  std::printf(
      "%s %-11s RMSE position %.3f m (relative to frame 0 %.3f m), velocity %.3f m/s, "
      "rotation %.2f deg (worst keyframe pair %.2f deg)\n",
      name, label.c_str(), r.position_m, r.relative_position_m, r.velocity_mps, r.rotation_deg,
      r.max_pair_rotation_deg);
}

// The motion field over each keyframe's feature interval (solveVelocityOverInterval) with the
// true pose, rate, biases and plane: what the model and the front end's velocities leave, without
// the initializer's pose and plane errors. RMSE over the window, m/s. *at_end_mps: the same for the
// field at the interval's end with its mean rate (solveVelocity), the model before the midpoint.
double motionFieldErrorAtTruth(const SimWindow& w, const Vec3& g_w, double* at_end_mps) {
  double sum = 0.0;
  double sum_end = 0.0;
  for (size_t k = 0; k < w.window.size(); ++k) {
    const NavState& t = w.truth[k];
    const SE3 T_w_b(t.q_w_b, t.p_w_b);
    const SE3 T_w_c = T_w_b * w.calib.cam0.T_b_c;
    const imu::Preintegration& interval = *w.window[k].imu_over_feature_interval;
    const imu::PreintegratedDeltas deltas =
        interval.corrected({t.bias_gyro_radps, t.bias_accel_mps2});
    const MotionFieldFrame end{
        T_w_b, w.calib.cam0.T_b_c, logQuat(deltas.q_i_j) / interval.dtSeconds(),
        T_w_c.rotation().transpose() * Vec3(0, 0, -1), T_w_c.translation().z() - w.ground_z_m};
    std::vector<FeatureVelocity> features;
    for (const auto& f : w.window[k].features.features) {
      if (f.age > 1) features.push_back({f.xy, f.velocity_xy_per_s});
    }
    const double huber = InitParams().velocity_huber_px_per_s / w.calib.cam0.model.fu();
    const int min_features = InitParams().min_velocity_features;
    const auto v = solveVelocityOverInterval(end, deltas, interval.dtSeconds(), g_w, features,
                                             t.v_w_b, huber, min_features);
    const auto v_end = solveVelocity(end, features, t.v_w_b, huber, min_features);
    if (!v || !v_end) return INFINITY;
    sum += (*v - t.v_w_b).squaredNorm();
    sum_end += (*v_end - t.v_w_b).squaredNorm();
  }
  const double n = static_cast<double>(w.window.size());
  *at_end_mps = std::sqrt(sum_end / n);
  return std::sqrt(sum / n);
}

struct Measured {
  InitResult homography;
  InitResult pnp;
  Rmse imu_only;
  Rmse homography_rmse;
  double motion_field_at_truth_mps = 0.0;
  Rmse pnp_rmse;
  // The window without its right-camera observations: PnP, and the gyro-aided homography with
  // the plane scale falling back to the IMU's.
  InitResult pnp_no_stereo;
  InitResult imu_scale_no_stereo;
  Rmse imu_scale_rmse;
};

Measured measure(const std::string& scenario, const std::string& scene, double duration_s) {
  const test::TempDir tmp;
  const SimWindow w = buildWindow(tmp, scenario, scene, duration_s);
  EXPECT_EQ(w.window.size(), kWindowSize);
  Measured m;
  if (w.window.size() != kWindowSize) return m;
  const std::string label = scenario + "/" + scene;
  std::printf("%s: window %.2f-%.2f s after the start, %zu-%zu features per keyframe\n",
              label.c_str(), nsToSeconds(w.window.front().t_ns - w.t0_ns),
              nsToSeconds(w.window.back().t_ns - w.t0_ns),
              w.window.front().features.features.size(), w.window.back().features.features.size());
  std::vector<NavState> input;
  for (const WindowFrame& f : w.window) input.push_back(f.state);
  m.imu_only = rmse(input, w.truth);
  print(label.c_str(), "imu-only", m.imu_only);
  const Vec3 g_w(0, 0, -9.81);
  InitParams params;
  params.method = InitMethod::kHomography;
  m.homography = initialize(params, w.window, w.calib, g_w);
  double at_end_mps = 0.0;
  m.motion_field_at_truth_mps = motionFieldErrorAtTruth(w, g_w, &at_end_mps);
  std::printf(
      "%s motion field at the true states: velocity RMSE %.4f m/s (at the interval's end %.4f)\n",
      label.c_str(), m.motion_field_at_truth_mps, at_end_mps);
  params.method = InitMethod::kPnp;
  m.pnp = initialize(params, w.window, w.calib, g_w);
  EXPECT_TRUE(m.homography.success) << m.homography.failure;
  EXPECT_TRUE(m.pnp.success) << m.pnp.failure;
  if (m.homography.success) {
    m.homography_rmse = rmse(m.homography.states, w.truth);
    print(label.c_str(), "homography", m.homography_rmse);
    std::printf("%s homography: scale %.3f m, chosen %s, %d inliers, %d IMU velocities\n",
                label.c_str(), m.homography.scale.value_or(0.0),
                m.homography.chosen_solution.c_str(), m.homography.homography_inliers,
                m.homography.imu_velocity_frames);
  }
  if (m.pnp.success) {
    m.pnp_rmse = rmse(m.pnp.states, w.truth);
    print(label.c_str(), "pnp", m.pnp_rmse);
  }
  std::vector<WindowFrame> mono = w.window;
  for (WindowFrame& f : mono) {
    for (frontend::FeatureObservation& obs : f.features.features) obs.right.reset();
  }
  m.pnp_no_stereo = initialize(params, mono, w.calib, g_w);
  params.method = InitMethod::kHomography;
  params.homography_rotation = HomographyRotation::kGyro;
  params.scale_source = ScaleSource::kPlane;
  params.imu_scale_fallback = true;
  m.imu_scale_no_stereo = initialize(params, mono, w.calib, g_w);
  if (m.imu_scale_no_stereo.success) {
    m.imu_scale_rmse = rmse(m.imu_scale_no_stereo.states, w.truth);
    print(label.c_str(), "no stereo, IMU scale", m.imu_scale_rmse);
    std::printf(
        "%s no stereo: IMU scale %.3f m (sigma %.3f), stereo plane scale %s m\n", label.c_str(),
        m.imu_scale_no_stereo.scale.value_or(0.0),
        m.imu_scale_no_stereo.scale_imu_sigma_m.value_or(0.0),
        m.homography.scale_plane_m ? std::to_string(*m.homography.scale_plane_m).c_str() : "-");
  }
  return m;
}

// Absolute bounds, the same for every take-off (RMSE over the 10-keyframe window; the positions
// relative to frame 0, whose error is the IMU-only drift both methods start from).
// Homography: per pair, ~100-150 features tracked to 0.15 px median / 1.3 px 95 % (lib/frontend
// figures) fit H to ~1e-4 and the decomposition divides that by the step over the depth,
// |t| / d ~ 0.05-0.1 at keyframes 0.05-0.1 s apart: ~0.1-0.3 degrees per pair, correlated along
// the climb (test_homography), so up to ~9 x 0.3 = 2.7 degrees: bound 4 degrees. Positions:
// ~1 m travelled in the window with < 5 % scale error and < 0.07 rad of attitude error:
// < 0.1 m; bound 0.15 m. Velocity: the motion field over the 50 ms frame interval the image
// velocity is a backward difference over, with that interval's mean rate (the rotor vibration,
// up to 2e-4 rad x 2 pi x 61 Hz = 0.08 rad/s, averages out of both) and the attitude and plane
// errors (< 0.1 m/s each): bound 0.25 m/s.
// PnP: 12-150 stereo points per keyframe (12-25 on the helipad, where KLT finds few stereo
// matches) at 0.2 px median / 0.8 px 95 % stereo error, each pose solved against points
// triangulated at the previous poses, so the errors accumulate: bound 5 degrees and 0.25 m.
void expectAccurate(const Measured& m) {
  ASSERT_TRUE(m.homography.success && m.pnp.success);
  EXPECT_LT(m.homography_rmse.rotation_deg, 4.0);
  EXPECT_LT(m.homography_rmse.relative_position_m, 0.15);
  EXPECT_LT(m.homography_rmse.velocity_mps, 0.25);
  EXPECT_LT(m.pnp_rmse.rotation_deg, 5.0);
  EXPECT_LT(m.pnp_rmse.relative_position_m, 0.25);
}

// Without stereo PnP has nothing to work on, while the homography chain scaled by the IMU
// alignment initializes (the paper's premise). Its scale against the stereo plane distances of
// the same window (good to ~1 %): measured 0.85-1.10 on the sixteen take-offs of
// lib/init/README.md, where the alignment's own deviation is at most 5 % (max_imu_scale_sigma);
// bound 20 %. Positions: ~1 m in the window, at most 20 % scale error: bound 0.25 m. The oblique
// take-offs' windows last 0.45 s of a nearly steady climb, which does not determine the scale
// (the alignment's deviation is 17-50 % of it): the gate rejects it, and in the pipeline a later
// window initializes.
void expectImuScaleWithoutStereo(const Measured& m, bool determined) {
  EXPECT_FALSE(m.pnp_no_stereo.success);
  if (!determined) {
    EXPECT_FALSE(m.imu_scale_no_stereo.success);
    EXPECT_NE(m.imu_scale_no_stereo.failure.find("is uncertain by"), std::string::npos)
        << m.imu_scale_no_stereo.failure;
    return;
  }
  ASSERT_TRUE(m.imu_scale_no_stereo.success) << m.imu_scale_no_stereo.failure;
  EXPECT_EQ(m.imu_scale_no_stereo.scale_source, "imu");
  ASSERT_TRUE(m.homography.scale_plane_m);
  EXPECT_NEAR(*m.imu_scale_no_stereo.scale / *m.homography.scale_plane_m, 1.0, 0.2);
  EXPECT_LT(m.imu_scale_rmse.relative_position_m, 0.25);
}

// On the plane scenes the motion field at the true states is limited by the front end's
// velocities (0.15 px median track error over 50 ms: ~3 px/s per feature, ~0.01 m/s over 100
// features at 1-2 m) and the second-order remainder of the midpoint (~2e-4 m/s): bound 0.05 m/s.
// The lawn is no plane z = 0 (grass up to 0.2 m), so its figure is printed, not bounded.
void expectMotionFieldAtTruth(const Measured& m) { EXPECT_LT(m.motion_field_at_truth_mps, 0.05); }

// With the albedo cache instead of the reference renderer (tests/sim_dataset.h), both
// initializers fail on this window: PnP (for the scale, or the poses) on 14 triangulated points
// at keyframe 7. The helipad's apron is the paper's case of few features.
TEST(InitOnSimulation, VerticalTakeoffHelipad) {
  const Measured m = measure("vertical_takeoff", "helipad", 7.0);
  expectAccurate(m);
  expectMotionFieldAtTruth(m);
  expectImuScaleWithoutStereo(m, true);
}

TEST(InitOnSimulation, VerticalTakeoffAsphalt) {
  const Measured m = measure("vertical_takeoff", "asphalt", 7.0);
  expectAccurate(m);
  expectMotionFieldAtTruth(m);
  expectImuScaleWithoutStereo(m, true);
}

TEST(InitOnSimulation, ObliqueTakeoffHelipad) {
  const Measured m = measure("oblique_takeoff", "helipad", 6.0);
  expectAccurate(m);
  expectMotionFieldAtTruth(m);
  expectImuScaleWithoutStereo(m, false);
}

TEST(InitOnSimulation, ObliqueTakeoffLawn) {
  const Measured m = measure("oblique_takeoff", "lawn", 6.0);
  expectAccurate(m);
  expectImuScaleWithoutStereo(m, false);
}

}  // namespace
}  // namespace hvio::init
