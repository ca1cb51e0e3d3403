// Front end measured on a simulated take-off over asphalt (flat ground z = 0) against the
// simulator's truth: the tracking error of every feature in the frames after its first one
// (its ground point from the first observation's ray and the true pose), and the stereo error
// of every left-right match (the ground point of the left ray projected into cam1).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <map>

#include "frontend/feature_tracker.h"
#include "io/asl_files.h"
#include "io/asl_reader.h"
#include "sim_dataset.h"
#include "test_utils.h"

namespace hvio::frontend {
namespace {

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(q * static_cast<double>(v.size() - 1))];
}

// Ground point (z = 0) on the ray of pixel uv of a camera at T_w_c.
Vec3 groundPoint(const CameraModel& cam, const SE3& T_w_c, const Vec2& uv) {
  const Vec3 d = T_w_c.rotation() * cam.unproject(uv);
  const Vec3& c = T_w_c.translation();
  return c - c.z() / d.z() * d;
}

struct Errors {
  std::vector<double> tracking_px;
  std::vector<double> stereo_px;
  int frames = 0;
};

// 0.5 s at rest 0.5 m above the asphalt, then a climb to 2 m with a turn of 5 degrees: 2.5 s.
Errors measure(const test::TempDir& tmp, test::Renderer renderer) {
  const std::string dir = tmp / "asphalt";
  test::simulateDataset(
      "configs/sim/vertical_takeoff.yaml",
      {"duration_s=2.5", "seed=3", "scene=asphalt",
       "trajectory.waypoints=[0.0, 0, 0, 0.5, 20, 0.5, 0, 0, 0.5, 20, 2.5, 0.1, 0.05, 2.0, 25]"},
      dir, renderer);

  AslDataset dataset(dir);
  const Calibration& calib = dataset.calibration();
  std::map<int64_t, NavState> truth;
  for (const NavState& s : readStateCsv(dataset.layout().groundTruth() + "/data.csv").states) {
    truth[s.t_ns] = s;
  }
  FeatureTracker tracker(FrontendParams(), calib);
  std::map<int64_t, Vec3> ground_points;
  Errors errors;
  while (auto m = dataset.next()) {
    const auto* frame = std::get_if<StereoFrame>(&*m);
    if (!frame) continue;
    ++errors.frames;
    const NavState& s = truth.at(frame->t_ns);
    const SE3 T_w_b(s.q_w_b, s.p_w_b);
    const SE3 T_w_c0 = T_w_b * calib.cam0.T_b_c;
    const SE3 T_c1_w = (T_w_b * calib.cam1.T_b_c).inverse();
    for (const FeatureObservation& f : tracker.process(*frame).features) {
      const Vec3 p_now = groundPoint(calib.cam0.model, T_w_c0, f.uv_px);
      const auto [it, first] = ground_points.emplace(f.id, p_now);
      Vec2 uv;
      if (!first && calib.cam0.model.project(T_w_c0.inverse() * it->second, &uv)) {
        errors.tracking_px.push_back((uv - f.uv_px).norm());
      }
      if (f.right && calib.cam1.model.project(T_c1_w * p_now, &uv)) {
        errors.stereo_px.push_back((uv - f.right->uv_px).norm());
      }
    }
  }
  return errors;
}

void expectSubPixel(test::Renderer renderer) {
  const test::TempDir tmp;
  const Errors e = measure(tmp, renderer);
  ASSERT_EQ(e.frames, 51);
  ASSERT_GT(e.tracking_px.size(), 2000u);
  ASSERT_GT(e.stereo_px.size(), 2000u);
  const double track_median = percentile(e.tracking_px, 0.5);
  const double track_95 = percentile(e.tracking_px, 0.95);
  const double stereo_median = percentile(e.stereo_px, 0.5);
  const double stereo_95 = percentile(e.stereo_px, 0.95);
  std::printf(
      "asphalt (%s renderer), %d frames: tracking error median %.3f px, 95 %% %.3f px (%zu obs); "
      "stereo error median %.3f px, 95 %% %.3f px (%zu matches)\n",
      renderer == test::Renderer::kReference ? "reference" : "albedo cache", e.frames, track_median,
      track_95, e.tracking_px.size(), stereo_median, stereo_95, e.stereo_px.size());
  // Tracking error accumulates over a feature's age (each KLT step adds ~0.1 px of a rendered,
  // noisy, motion-blurred texture) and includes the first observation's own error; RANSAC keeps
  // tracks within 1 px of an epipolar line. Median 0.5 px is the sub-pixel bound, 95 % within
  // 2 px: a drifting or wrong track exceeds both quickly.
  EXPECT_LT(track_median, 0.5);
  EXPECT_LT(track_95, 2.0);
  // A stereo match is one KLT step (plus the 2 px epipolar gate): median 0.5 px, 95 % 1.5 px.
  EXPECT_LT(stereo_median, 0.5);
  EXPECT_LT(stereo_95, 1.5);
}

TEST(FrontendOnSimulatedAsphalt, SubPixelTrackingAndStereoErrors) {
  expectSubPixel(test::Renderer::kReference);
}

// The same bounds on what the faster albedo cache draws.
TEST(FrontendOnSimulatedAsphalt, SubPixelWithTheAlbedoCache) {
  expectSubPixel(test::Renderer::kAlbedoCache);
}

}  // namespace
}  // namespace hvio::frontend
