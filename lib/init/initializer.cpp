#include "init/initializer.h"

#include <opencv2/core.hpp>

#include <stdexcept>

#include "init/gyro_bias.h"
#include "init/methods.h"

namespace hvio::init {

std::vector<SE3> bodyPoses(const std::vector<SE3>& T_w_c, const SE3& T_b_c) {
  std::vector<SE3> T_w_b;
  for (const SE3& T : T_w_c) T_w_b.push_back(T * T_b_c.inverse());
  return T_w_b;
}

Vec3 gyroBiasOfPoses(const std::vector<SE3>& T_w_b, const std::vector<WindowFrame>& window) {
  std::vector<Quat> q_w_b;
  for (const SE3& T : T_w_b) q_w_b.push_back(T.quat());
  return solveGyroBias(q_w_b, window);
}

void setStates(const std::vector<WindowFrame>& window, const std::vector<SE3>& T_w_b,
               const std::vector<Vec3>& v_w_b, const Vec3& bias_gyro, InitResult* result) {
  result->bias.gyro_radps = bias_gyro;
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
