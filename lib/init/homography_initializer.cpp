// Paper III.B-E on a window of keyframes: for each consecutive pair the homography's rotation,
// up-to-scale translation and plane normal (eq. 2-5, or with homography_rotation: gyro the
// gyro's rotation and the fitted translation and normal); the scale from the stereo PnP poses
// (eq. 6-8) or the stereo points' plane distances (scale_source: plane); the chain from the first
// keyframe's IMU-only pose; then the gyroscope bias and the velocity of every keyframe from the
// motion field of the plane (eq. 9-14).
#include <algorithm>
#include <cmath>
#include <string>

#include <spdlog/spdlog.h>

#include "core/statistics.h"
#include "init/geometry.h"
#include "init/gyro_homography.h"
#include "init/homography.h"
#include "init/imu_scale.h"
#include "init/methods.h"
#include "init/motion_field.h"

namespace hvio::init {
namespace {

// The ground plane in a keyframe's camera: n_c^T p_c = d_m.
struct Plane {
  Vec3 n_c = Vec3::UnitZ();
  double d_m = 1.0;
};

InitResult failed(std::string why) {
  InitResult r;
  r.failure = std::move(why);
  return r;
}

// The stereo points' distances n_c^T p_c to the plane through them: their median and number.
struct StereoDistance {
  double d_m = 0.0;
  int points = 0;
};

std::optional<StereoDistance> stereoPlaneDistance(const frontend::FrameFeatures& frame,
                                                  const Vec3& n_c, const SE3& T_c0_c1) {
  std::vector<double> d;
  for (const frontend::FeatureObservation& f : frame.features) {
    if (const auto p = triangulateFeature(f, T_c0_c1)) d.push_back(n_c.dot(*p));
  }
  if (d.empty()) return std::nullopt;
  return StereoDistance{median(d), static_cast<int>(d.size())};
}

// The scale s = d_0 from every keyframe's stereo plane distance d_k = s c_k: least squares
// weighted by the number of points (the median's variance goes as 1 / n), over the keyframes
// with at least min_points; nullopt if none has.
std::optional<double> planeScale(const std::vector<std::optional<StereoDistance>>& distances,
                                 const std::vector<double>& c, int min_points) {
  double numerator = 0.0;
  double denominator = 0.0;
  for (size_t k = 0; k < distances.size(); ++k) {
    const std::optional<StereoDistance>& d = distances[k];
    if (!d || d->points < min_points) continue;
    numerator += d->points * c[k] * d->d_m;
    denominator += d->points * c[k] * c[k];
  }
  if (denominator <= 0.0) return std::nullopt;
  return numerator / denominator;
}

// R_cj_ci of the pre-integrated gyro from keyframe i to j = i + 1, corrected to keyframe i's
// gyro bias (the IMU-only phase's static alignment).
Mat3 gyroRotation(const WindowFrame& i, const WindowFrame& j, const SE3& T_b_c) {
  const Quat q_bi_bj = gyroDelta(i, j);
  return (T_b_c.quat().conjugate() * q_bi_bj * T_b_c.quat()).conjugate().toRotationMatrix();
}

}  // namespace

InitResult initializeHomography(const InitParams& params, const std::vector<WindowFrame>& window,
                                const Calibration& calibration, const Vec3& g_w) {
  const SE3& T_b_c = calibration.cam0.T_b_c;
  const double focal_px = calibration.cam0.model.fu();
  InitResult result;
  // Eq. 2-5 for every pair: rotation R_cj_ci, t_bar = t_ci_cj / d_i (OpenCV's t is t_cj_ci / d_i;
  // eq. 7 is written for t_ci_cj = -R_cj_ci^T t_cj_ci) and the normal in camera i. With the
  // gyro's rotation the same quantities come from the homography's inliers by
  // estimatePlaneMotionGivenRotation, and no decomposition is chosen.
  const bool gyro = params.homography_rotation == HomographyRotation::kGyro;
  std::vector<PlaneMotion> motions;
  std::vector<Vec3> t_bar_ci_cj;
  std::vector<PairDiagnostics> pairs;
  for (size_t i = 0; i + 1 < window.size(); ++i) {
    const std::string pair = "keyframes " + std::to_string(i) + "-" + std::to_string(i + 1);
    std::vector<Vec2> xy_i;
    std::vector<Vec2> xy_j;
    for (const auto& [a, b] : commonFeatures(window[i].features, window[i + 1].features)) {
      xy_i.push_back(a->xy);
      xy_j.push_back(b->xy);
    }
    // Eq. 4 telescoped: the normal in camera i is world down seen from the IMU-only attitude at
    // t_i, which is n_0 = [0, 0, 1] propagated by the camera rotations, except that n_0 comes
    // from the static alignment instead of assuming the camera exactly parallel to the ground.
    // World down points from the camera to the ground, as OpenCV's n (n^T p = d > 0).
    const Vec3 n_prior_ci = (window[i].state.q_w_b * T_b_c.quat()).conjugate() * Vec3(0, 0, -1);
    std::string failure;
    const double threshold = params.homography_ransac_px / focal_px;
    std::optional<HomographyFit> fit;
    std::optional<PlaneMotion> motion;
    if (gyro) {
      fit = fitHomography(xy_i, xy_j, threshold, params.min_features, &failure);
      if (fit) {
        std::vector<Vec2> inliers_i;
        std::vector<Vec2> inliers_j;
        for (size_t k : fit->inliers) {
          inliers_i.push_back(xy_i[k]);
          inliers_j.push_back(xy_j[k]);
        }
        motion = estimatePlaneMotionGivenRotation(inliers_i, inliers_j,
                                                  gyroRotation(window[i], window[i + 1], T_b_c),
                                                  n_prior_ci, params.fix_prior_normal, &failure);
      }
    } else if (const auto h = estimateHomography(xy_i, xy_j, n_prior_ci, threshold,
                                                 params.min_features, &failure)) {
      fit = *h;
      motion = h->motion();
      if (!result.chosen_solution.empty()) result.chosen_solution += ",";
      result.chosen_solution += std::to_string(h->chosen);
    }
    if (!motion) return failed(pair + ": " + failure);
    PairDiagnostics diagnostics;
    diagnostics.homography_inliers = static_cast<int>(fit->inliers.size());
    diagnostics.normal_to_prior_deg =
        std::acos(std::clamp(motion->n_ci.dot(n_prior_ci), -1.0, 1.0)) * 180.0 / M_PI;
    pairs.push_back(diagnostics);
    motions.push_back(*motion);
    t_bar_ci_cj.push_back(-motion->R_cj_ci.transpose() * motion->t_over_d);
    result.homography_inliers += static_cast<int>(fit->inliers.size());
    result.homography_indicator.insert(result.homography_indicator.end(), fit->indicator.begin(),
                                       fit->indicator.end());
  }
  if (gyro) result.chosen_solution = "gyro";

  // The pairs' plane distances are not independent: d_j = d_i - n_ci^T t_ci_cj = d_i (1 - n_ci^T
  // t_bar_i), so t_ci_cj = s c_i t_bar_i with one scale s = d_0 and c_0 = 1, c_j = c_i (1 -
  // n_ci^T t_bar_i). The normal of every keyframe: its pair's, the last one the previous pair's
  // moved into its camera.
  std::vector<double> c{1.0};
  std::vector<Vec3> n_c;
  for (size_t i = 0; i < motions.size(); ++i) {
    c.push_back(c[i] * (1.0 - motions[i].n_ci.dot(t_bar_ci_cj[i])));
    n_c.push_back(motions[i].n_ci);
  }
  n_c.push_back(motions.back().R_cj_ci * motions.back().n_ci);
  const SE3 T_c0_c1 = calibration.T_c0_c1();
  std::vector<std::optional<StereoDistance>> distances;
  for (size_t k = 0; k < window.size(); ++k) {
    distances.push_back(stereoPlaneDistance(window[k].features, n_c[k], T_c0_c1));
  }
  result.scale_plane_m = planeScale(distances, c, params.min_plane_points);

  // Eq. 6 at scale s: from the first keyframe's IMU-only pose; the rotations do not depend on s
  // and the positions relative to camera 0 are s times those at s = 1.
  const auto chain = [&](double s) {
    std::vector<SE3> T_w_c{SE3(window[0].state.q_w_b, window[0].state.p_w_b) * T_b_c};
    for (size_t i = 0; i < motions.size(); ++i) {
      const Mat3 R_ci_cj = motions[i].R_cj_ci.transpose();
      T_w_c.push_back(T_w_c[i] * SE3(R_ci_cj, Vec3(s * c[i] * t_bar_ci_cj[i])));
    }
    return T_w_c;
  };
  {
    // The attitudes rotate the specific force (~g) into the world, so their error weighs g
    // against the window's acceleration of a few tenths of g: they are the gyro's from keyframe 0
    // (as in the gyro-aided chain), not the decomposition's.
    const std::vector<SE3> T_w_c_unit = chain(1.0);
    std::vector<Vec3> p_c0_ck_unit;
    std::vector<Quat> q_w_b{window[0].state.q_w_b};
    for (const SE3& T : T_w_c_unit) {
      p_c0_ck_unit.push_back(T.translation() - T_w_c_unit[0].translation());
    }
    for (size_t k = 1; k < window.size(); ++k) {
      q_w_b.push_back(q_w_b.back() * gyroDelta(window[k - 1], window[k]));
    }
    const imu::ImuBias bias{window[0].state.bias_gyro_radps, window[0].state.bias_accel_mps2};
    if (const auto imu =
            alignScaleWithImu(p_c0_ck_unit, q_w_b, T_b_c.translation(), window, bias, g_w)) {
      result.scale_imu_m = imu->s_m;
      result.scale_imu_sigma_m = imu->sigma_m;
    }
  }

  // The stereo measurement of the scale (eq. 8 or the plane distances), or why there is none.
  std::string stereo_failure;
  std::optional<double> s_stereo;
  if (params.scale_source == ScaleSource::kPlane) {
    s_stereo = result.scale_plane_m;
    if (!s_stereo) {
      stereo_failure =
          "no keyframe has " + std::to_string(params.min_plane_points) + " stereo points";
    }
  } else if (params.scale_source == ScaleSource::kEq8) {
    // Eq. 6-8. PnP against the stereo points gives the metric camera poses T_w_c (eq. 6's
    // T_w_cj; the T_w_bi it is related to is the PnP estimate of keyframe i), so eq. 7's t_hat_i
    // = R_ci_w (t_w_cj - t_w_ci). Eq. 8 stacked over the window's pairs solves s: a keyframe
    // step of a few centimetres against PnP positions good to ~1-2 cm leaves a single pair's s
    // uncertain by tens of percent.
    if (const auto T_w_c_pnp = pnpCameraPoses(params, window, calibration, &stereo_failure)) {
      double numerator = 0.0;
      double denominator = 0.0;
      for (size_t i = 0; i < motions.size(); ++i) {
        const SE3& T_w_ci = (*T_w_c_pnp)[i];
        const Vec3 t_hat = T_w_ci.inverse() * (*T_w_c_pnp)[i + 1].translation();  // eq. 7
        const Vec3 a = c[i] * t_bar_ci_cj[i];
        numerator += a.dot(t_hat);
        denominator += a.squaredNorm();
      }
      const double s = numerator / denominator;  // eq. 8
      result.scale_eq8_m = s;
      const std::optional<StereoDistance>& d_stereo = distances[0];
      // With OpenCV's normalization s is keyframe 0's distance to the plane, which its stereo
      // points measure independently.
      if (std::isfinite(s) && s > 0.0 && d_stereo &&
          std::abs(s - d_stereo->d_m) <= params.max_scale_deviation * d_stereo->d_m) {
        s_stereo = s;
      } else {
        stereo_failure =
            std::to_string(s) + " m is not the stereo plane distance " +
            (d_stereo ? std::to_string(d_stereo->d_m) + " m" : std::string("(no stereo points)"));
      }
    }
  }
  double s = 0.0;
  if (s_stereo) {
    s = *s_stereo;
    result.scale_source = params.scale_source == ScaleSource::kPlane ? "plane" : "eq8";
  } else if (params.scale_source == ScaleSource::kImu || params.imu_scale_fallback) {
    if (!result.scale_imu_m) {
      return failed("scale: " + (stereo_failure.empty() ? "" : stereo_failure + "; ") +
                    "the IMU alignment gives no positive scale");
    }
    if (*result.scale_imu_sigma_m > params.max_imu_scale_sigma * *result.scale_imu_m) {
      return failed("scale: " + (stereo_failure.empty() ? "" : stereo_failure + "; ") +
                    "the IMU's " + std::to_string(*result.scale_imu_m) + " m is uncertain by " +
                    std::to_string(*result.scale_imu_sigma_m) + " m");
    }
    s = *result.scale_imu_m;
    result.scale_source = "imu";
  } else {
    return failed("scale: " + stereo_failure);
  }
  result.scale = s;
  spdlog::debug("homography init: scale {:.3f} m from {} (eq. 8 {}, stereo planes {}, IMU {})", s,
                result.scale_source, result.scale_eq8_m ? std::to_string(*result.scale_eq8_m) : "-",
                result.scale_plane_m ? std::to_string(*result.scale_plane_m) : "-",
                result.scale_imu_m ? std::to_string(*result.scale_imu_m) : "-");

  const std::vector<SE3> T_w_c = chain(s);
  std::vector<Plane> planes;
  for (size_t k = 0; k < window.size(); ++k) planes.push_back({n_c[k], s * c[k]});

  const std::vector<SE3> T_w_b = bodyPoses(T_w_c, T_b_c);
  const Vec3 bias_gyro = gyroBiasOfPoses(params, T_w_b, window);
  std::vector<Vec3> v_w_b;
  for (size_t k = 0; k < window.size(); ++k) {
    std::vector<FeatureVelocity> features;
    for (const frontend::FeatureObservation& obs : window[k].features.features) {
      // A feature seen for the first time has no measured velocity.
      if (obs.age > 1) features.push_back({obs.xy, obs.velocity_xy_per_s});
    }
    const WindowFrame& f = window[k];
    std::optional<Vec3> v;
    Mat3 P_field = Mat3::Zero();
    if (f.imu_over_feature_interval) {
      const imu::Preintegration& interval = *f.imu_over_feature_interval;
      const MotionFieldFrame end{T_w_b[k], T_b_c, Vec3::Zero(), planes[k].n_c, planes[k].d_m};
      v = solveVelocityOverInterval(end, interval.corrected({bias_gyro, f.state.bias_accel_mps2}),
                                    interval.dtSeconds(), g_w, features, f.state.v_w_b,
                                    params.velocity_huber_px_per_s / focal_px,
                                    params.min_velocity_features, &P_field);
    }
    // Fused with the IMU-only velocity by their covariances, v_imu + P_imu (P_imu + P_field)^-1
    // (v_field - v_imu): the motion field's where its covariance vanishes (exact features).
    if (v && params.velocity_fusion == VelocityFusion::kCovariance &&
        f.velocity_sigma_mps.minCoeff() > 0.0) {
      const Mat3 P_imu = f.velocity_sigma_mps.cwiseAbs2().asDiagonal();
      v = Vec3(f.state.v_w_b + P_imu * (P_imu + P_field).ldlt().solve(*v - f.state.v_w_b));
    }
    // Too few tracked features for the motion field, or no IMU over their interval: keep the
    // IMU-only velocity.
    if (!v) ++result.imu_velocity_frames;
    v_w_b.push_back(v ? *v : window[k].state.v_w_b);
  }
  result.pairs = std::move(pairs);
  setStates(window, T_w_b, v_w_b, bias_gyro, &result);
  return result;
}

}  // namespace hvio::init
