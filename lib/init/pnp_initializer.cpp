// VINS-Fusion's stereo + IMU initialization (estimator.cpp initFramePoseByPnP, triangulate,
// solveGyroscopeBias): the first keyframe keeps its IMU-only pose; every keyframe's stereo
// points are triangulated into the world at its pose, and the next keyframe's pose is the PnP
// solution against the points triangulated so far. Velocities stay the IMU-propagated ones.
#include <string>
#include <unordered_map>

#include "init/geometry.h"
#include "init/methods.h"

namespace hvio::init {

InitResult initializePnp(const InitParams& params, const std::vector<WindowFrame>& window,
                         const Calibration& calibration) {
  const SE3& T_b_c = calibration.cam0.T_b_c;
  const SE3 T_c0_c1 = calibration.T_c0_c1();
  const double threshold = params.pnp_ransac_px / calibration.cam0.model.fu();
  InitResult result;
  result.chosen_solution = "pnp";
  result.scale = 1.0;
  std::vector<SE3> T_w_c{SE3(window[0].state.q_w_b, window[0].state.p_w_b) * T_b_c};
  std::unordered_map<int64_t, Vec3> p_w;  // first triangulation of each feature, as VINS-Fusion
  auto triangulate = [&](const WindowFrame& frame, const SE3& T_w_ck) {
    for (const frontend::FeatureObservation& f : frame.features.features) {
      if (p_w.count(f.id)) continue;
      if (const auto p = triangulateFeature(f, T_c0_c1)) p_w.emplace(f.id, T_w_ck * *p);
    }
  };
  triangulate(window[0], T_w_c[0]);
  for (size_t k = 1; k < window.size(); ++k) {
    std::vector<Vec3> points_w;
    std::vector<Vec2> xy;
    for (const frontend::FeatureObservation& f : window[k].features.features) {
      const auto it = p_w.find(f.id);
      if (it == p_w.end()) continue;
      points_w.push_back(it->second);
      xy.push_back(f.xy);
    }
    const auto pnp = solvePnp(points_w, xy, threshold, params.min_features);
    if (!pnp) {
      result.failure = "keyframe " + std::to_string(k) + ": PnP failed on " +
                       std::to_string(points_w.size()) + " triangulated points";
      return result;
    }
    T_w_c.push_back(pnp->T_c_w.inverse());
    triangulate(window[k], T_w_c[k]);
  }
  const std::vector<SE3> T_w_b = bodyPoses(T_w_c, T_b_c);
  std::vector<Vec3> v_w_b;
  for (const WindowFrame& f : window) v_w_b.push_back(f.state.v_w_b);
  setStates(window, T_w_b, v_w_b, gyroBiasOfPoses(T_w_b, window), &result);
  return result;
}

}  // namespace hvio::init
