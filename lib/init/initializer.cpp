#include "init/initializer.h"

#include <opencv2/core.hpp>

#include <cmath>
#include <stdexcept>

#include "core/lie.h"
#include "init/gyro_bias.h"
#include "init/methods.h"

namespace hvio::init {

std::vector<SE3> bodyPoses(const std::vector<SE3>& T_w_c, const SE3& T_b_c) {
  std::vector<SE3> T_w_b;
  for (const SE3& T : T_w_c) T_w_b.push_back(T * T_b_c.inverse());
  return T_w_b;
}

Vec3 gyroBiasOfPoses(const InitParams& params, const std::vector<SE3>& T_w_b,
                     const std::vector<WindowFrame>& window) {
  if (params.gyro_bias == GyroBiasSource::kStatic) return window.front().state.bias_gyro_radps;
  std::vector<Quat> q_w_b;
  for (const SE3& T : T_w_b) q_w_b.push_back(T.quat());
  std::optional<GyroBiasPrior> prior;
  // Fused with a prior of unknown deviation (after a reset, or a start not at rest): the
  // visual rotations alone.
  if (params.gyro_bias == GyroBiasSource::kFused && window.front().bias_gyro_sigma_radps > 0.0) {
    prior = GyroBiasPrior{window.front().bias_gyro_sigma_radps, params.visual_rotation_sigma_rad};
  }
  return solveGyroBias(q_w_b, window, prior);
}

Quat gyroDelta(const WindowFrame& i, const WindowFrame& j) {
  imu::ImuBias bias = j.imu_from_previous->linearizationBias();
  bias.gyro_radps = i.state.bias_gyro_radps;
  return j.imu_from_previous->corrected(bias).q_i_j;
}

void setStates(const std::vector<WindowFrame>& window, const std::vector<SE3>& T_w_b,
               const std::vector<Vec3>& v_w_b, const Vec3& bias_gyro, InitResult* result) {
  result->bias.gyro_radps = bias_gyro;
  result->bias_gyro_before_radps = window.front().state.bias_gyro_radps;
  result->pairs.resize(window.size() - 1);
  for (size_t k = 0; k + 1 < window.size(); ++k) {
    const Quat q_bk_bk1 = T_w_b[k].quat().conjugate() * T_w_b[k + 1].quat();
    result->pairs[k].rotation_to_gyro_deg =
        logQuat(gyroDelta(window[k], window[k + 1]).conjugate() * q_bk_bk1).norm() * 180.0 / M_PI;
  }
  result->bias.accel_mps2 = window.front().state.bias_accel_mps2;
  result->states.clear();
  for (size_t k = 0; k < window.size(); ++k) {
    NavState s;
    s.t_ns = window[k].t_ns;
    s.p_w_b = T_w_b[k].translation();
    s.q_w_b = T_w_b[k].quat();
    s.v_w_b = v_w_b[k];
    s.bias_gyro_radps = result->bias.gyro_radps;
    s.bias_accel_mps2 = result->bias.accel_mps2;
    result->states.push_back(s);
  }
  result->success = true;
  result->failure.clear();
}

InitResult initialize(const InitParams& params, const std::vector<WindowFrame>& window,
                      const Calibration& calibration, const Vec3& g_w) {
  if (window.size() < 2) {
    throw std::invalid_argument("initialize: the window needs at least two keyframes, got " +
                                std::to_string(window.size()));
  }
  for (size_t k = 1; k < window.size(); ++k) {
    if (!window[k].imu_from_previous) {
      throw std::invalid_argument("initialize: keyframe " + std::to_string(k) +
                                  " of the window has no imu_from_previous");
    }
    if (window[k].t_ns <= window[k - 1].t_ns) {
      throw std::invalid_argument("initialize: keyframe times must increase (keyframe " +
                                  std::to_string(k) + ")");
    }
  }
  try {
    return params.method == InitMethod::kHomography
               ? initializeHomography(params, window, calibration, g_w)
               : initializePnp(params, window, calibration);
  } catch (const cv::Exception& e) {
    // OpenCV rejects degenerate input (collinear or repeated points, a singular H) by throwing:
    // on real data that is a failed attempt, not a failed run.
    InitResult failed;
    failed.failure = std::string("OpenCV: ") + e.what();
    return failed;
  }
}

}  // namespace hvio::init
