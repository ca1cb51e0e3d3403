// VINS-Fusion's stereo + IMU initialization (estimator.cpp initFramePoseByPnP, triangulate,
// solveGyroscopeBias): the first keyframe keeps its IMU-only pose; every keyframe's stereo
// points are triangulated into the world at its pose, and the next keyframe's pose is the PnP
// solution against the points triangulated so far. Velocities stay the IMU-propagated ones.
#include <string>

#include "init/geometry.h"
#include "init/methods.h"

namespace hvio::init {

std::optional<std::vector<SE3>> pnpCameraPoses(const InitParams& params,
                                               const std::vector<WindowFrame>& window,
                                               const Calibration& calibration,
                                               std::string* failure) {
  const SE3& T_b_c = calibration.cam0.T_b_c;
  const double threshold = params.pnp_ransac_px / calibration.cam0.model.fu();
  std::vector<SE3> T_w_c{SE3(window[0].state.q_w_b, window[0].state.p_w_b) * T_b_c};
  StereoMap map(calibration.T_c0_c1());
  map.add(window[0].features, T_w_c[0]);
  for (size_t k = 1; k < window.size(); ++k) {
    std::vector<Vec3> points_w;
    std::vector<Vec2> xy;
    map.correspondences(window[k].features, &points_w, &xy);
    const auto pnp = solvePnp(points_w, xy, threshold, params.min_pnp_points);
    if (!pnp) {
      *failure = "keyframe " + std::to_string(k) + ": PnP failed on " +
                 std::to_string(points_w.size()) + " triangulated points";
      return std::nullopt;
    }
    T_w_c.push_back(pnp->T_c_w.inverse());
    map.add(window[k].features, T_w_c[k]);
  }
  return T_w_c;
}

InitResult initializePnp(const InitParams& params, const std::vector<WindowFrame>& window,
                         const Calibration& calibration) {
  InitResult result;
  result.chosen_solution = "pnp";
  const auto T_w_c = pnpCameraPoses(params, window, calibration, &result.failure);
  if (!T_w_c) return result;
  const std::vector<SE3> T_w_b = bodyPoses(*T_w_c, calibration.cam0.T_b_c);
  std::vector<Vec3> v_w_b;
  for (const WindowFrame& f : window) v_w_b.push_back(f.state.v_w_b);
  setStates(window, T_w_b, v_w_b, gyroBiasOfPoses(params, T_w_b, window), &result);
  return result;
}

}  // namespace hvio::init
