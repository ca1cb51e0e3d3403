// Paper III.B-E on a window of keyframes: for each consecutive pair the homography's rotation
// and up-to-scale translation (eq. 2-5), scaled by the stereo PnP translation (eq. 6-8) and
// chained from the first keyframe's IMU-only pose; then the gyroscope bias and the velocity of
// every keyframe from the motion field of the plane (eq. 9-14).
#include <algorithm>
#include <cmath>
#include <string>

#include "init/geometry.h"
#include "init/homography.h"
#include "init/methods.h"
#include "init/motion_field.h"

namespace hvio::init {
namespace {

// The ground plane in a keyframe's camera: n_c^T p_c = d_m.
struct Plane {
  Vec3 n_c = Vec3::UnitZ();
  double d_m = 1.0;
};

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

InitResult failed(std::string why) {
  InitResult r;
  r.failure = std::move(why);
  return r;
}

std::string pairName(size_t i) {
  return "keyframes " + std::to_string(i) + "-" + std::to_string(i + 1) + ": ";
}

}  // namespace

InitResult initializeHomography(const InitParams& params, const std::vector<WindowFrame>& window,
                                const Calibration& calibration) {
  const SE3& T_b_c = calibration.cam0.T_b_c;
  const SE3 T_c0_c1 = calibration.T_c0_c1();
  const double focal_px = calibration.cam0.model.fu();
  InitResult result;
  std::vector<SE3> T_w_c{SE3(window[0].state.q_w_b, window[0].state.p_w_b) * T_b_c};
  std::vector<Plane> planes;
  std::vector<double> scales;
  for (size_t i = 0; i + 1 < window.size(); ++i) {
    const auto common = commonFeatures(window[i].features, window[i + 1].features);
    std::vector<Vec2> xy_i;
    std::vector<Vec2> xy_j;
    for (const auto& [a, b] : common) {
      xy_i.push_back(a->xy);
      xy_j.push_back(b->xy);
    }
    // Eq. 4 telescoped: the normal in camera i is world down seen from the IMU-only attitude at
    // t_i, which is n_0 = [0, 0, 1] propagated by the camera rotations, except that n_0 comes
    // from the static alignment instead of assuming the camera exactly parallel to the ground.
    // World down points from the camera to the ground, as OpenCV's n (n^T p = d > 0).
    const Vec3 n_prior_ci = (window[i].state.q_w_b * T_b_c.quat()).conjugate() * Vec3(0, 0, -1);
    std::string failure;
    const auto h =
        estimateHomography(xy_i, xy_j, n_prior_ci, params.homography_ransac_px / focal_px,
                           params.min_features, &failure);
    if (!h) return failed(pairName(i) + failure);
    const PlaneMotion& m = h->motion();
    result.homography_inliers += static_cast<int>(h->inliers.size());
    result.homography_indicator.insert(result.homography_indicator.end(), h->indicator.begin(),
                                       h->indicator.end());
    if (!result.chosen_solution.empty()) result.chosen_solution += ",";
    result.chosen_solution += std::to_string(h->chosen);

    // Eq. 6-7: the stereo points of keyframe i and their observations at j give the metric pose
    // of camera j. Expressed in camera i rather than the world, the T_w_bi T_b_c of eq. 6 drops
    // out of eq. 7 and PnP returns T_cj_ci directly.
    std::vector<Vec3> p_ci;
    std::vector<Vec2> xy_cj;
    std::vector<double> plane_distance_m;
    for (size_t k : h->inliers) {
      const auto p = triangulateFeature(*common[k].first, T_c0_c1);
      if (!p) continue;
      p_ci.push_back(*p);
      xy_cj.push_back(common[k].second->xy);
      plane_distance_m.push_back(m.n_ci.dot(*p));
    }
    const auto pnp = solvePnp(p_ci, xy_cj, params.pnp_ransac_px / focal_px, params.min_features);
    if (!pnp) {
      return failed(pairName(i) + "PnP failed on " + std::to_string(p_ci.size()) +
                    " stereo points");
    }
    // OpenCV's t is t_cj_ci / d; eq. 7 is written for t_ci_cj = -R_cj_ci^T t_cj_ci.
    const Vec3 t_bar_ci_cj = -m.R_cj_ci.transpose() * m.t_over_d;
    const Vec3 t_hat_ci_cj = pnp->T_c_w.inverse().translation();
    const double s = t_bar_ci_cj.dot(t_hat_ci_cj) / t_bar_ci_cj.squaredNorm();  // eq. 8
    // With OpenCV's normalization s is the plane distance d of camera i, which the stereo points
    // measure independently.
    const double d_stereo_m = median(plane_distance_m);
    if (!(std::isfinite(s) && s > 0.0) ||
        std::abs(s - d_stereo_m) > params.max_scale_deviation * d_stereo_m) {
      return failed(pairName(i) + "scale " + std::to_string(s) +
                    " m is not the stereo plane distance " + std::to_string(d_stereo_m) + " m");
    }
    scales.push_back(s);
    planes.push_back({m.n_ci, s});
    T_w_c.push_back(T_w_c[i] * SE3(Mat3(m.R_cj_ci.transpose()), Vec3(s * t_bar_ci_cj)));  // eq. 6
  }
  result.scale = median(scales);

  const std::vector<SE3> T_w_b = bodyPoses(T_w_c, T_b_c);
  const Vec3 bias_gyro = gyroBiasOfPoses(T_w_b, window);

  // The last keyframe has no next one: its plane is the previous pair's moved into its camera
  // (n_cj = R_cj_ci n_ci, d_j = d_i - n_ci^T t_ci_cj).
  const SE3 T_ci_cj = T_w_c[T_w_c.size() - 2].inverse() * T_w_c.back();
  const Plane& last = planes.back();
  planes.push_back(
      {T_ci_cj.rotation().transpose() * last.n_c, last.d_m - last.n_c.dot(T_ci_cj.translation())});
  std::vector<Vec3> v_w_b;
  for (size_t k = 0; k < window.size(); ++k) {
    std::vector<FeatureVelocity> features;
    for (const frontend::FeatureObservation& f : window[k].features.features) {
      // A feature seen for the first time has no measured velocity.
      if (f.age > 1) features.push_back({f.xy, f.velocity_xy_per_s});
    }
    const MotionFieldFrame frame{T_w_b[k], T_b_c, window[k].w_b_radps - bias_gyro, planes[k].n_c,
                                 planes[k].d_m};
    const auto v =
        solveVelocity(frame, features, window[k].state.v_w_b,
                      params.velocity_huber_px_per_s / focal_px, params.min_velocity_features);
    // Too few tracked features for the motion field: keep the IMU-only velocity.
    if (!v) ++result.imu_velocity_frames;
    v_w_b.push_back(v ? *v : window[k].state.v_w_b);
  }
  setStates(window, T_w_b, v_w_b, bias_gyro, &result);
  return result;
}

}  // namespace hvio::init
