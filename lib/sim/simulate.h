// hvio::sim public interface: scenario parameters, loaded from a scenario config
// (configs/sim/*.yaml), and simulate(), which writes an ASL dataset (DESIGN §4) with cam0,
// cam1, imu0, rtk0 and state_groundtruth_estimate0.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/calibration.h"
#include "io/config.h"
#include "sim/renderer.h"
#include "sim/scene.h"
#include "sim/sensor_models.h"
#include "sim/trajectory.h"

namespace hvio::sim {

struct StereoRigParams {
  int width = 640;
  int height = 400;
  double rate_hz = 20.0;
  double hfov_deg = 77.0;  // horizontal field of view of the undistorted pinhole
  Vec2 principal_offset_px = Vec2(2.6, -1.9);         // cam0, per 640 px of width
  Vec2 right_principal_offset_px = Vec2(-1.7, 2.3);   // cam1
  Vec4 distortion = Vec4(-0.12, 0.025, 3e-4, -2e-4);  // radtan k1 k2 p1 p2 (both cameras)
  double baseline_m = 0.1;
  // cam0 in the body: nominally looking down (image top towards body +x), tilted by
  // mount_rpy_deg (roll, pitch, yaw about the camera's x, y, z) and offset by lever_arm_m.
  Vec3 mount_rpy_deg = Vec3(1.5, -2.5, 0.8);
  Vec3 lever_arm_m = Vec3(0.06, 0.05, -0.08);
  Vec3 stereo_rpy_deg = Vec3(0.1, -0.15, 0.2);  // cam1 relative to cam0
  double right_gain = 0.96;                     // photometric response of cam1 relative to cam0
};

struct SimParams {
  uint64_t seed = 1;
  double duration_s = 0.0;      // 0: the whole trajectory; longer: hold the last waypoint
  double start_time_s = 1.6e9;  // time stamp of the first sample
  SceneType scene = SceneType::kHelipad;
  SceneParams scene_params;
  // Body (IMU) waypoints above the ground's support height (a resting rig stands on it).
  std::vector<Waypoint> waypoints = {{0.0, Vec3(0, 0, 0.18), 0.0},
                                     {3.0, Vec3(0, 0, 0.18), 0.0},
                                     {10.0, Vec3(0, 0, 5.0), 0.0},
                                     {14.0, Vec3(0, 0, 5.0), 0.0}};
  VibrationParams vibration;
  StereoRigParams rig;
  CameraRenderParams render;
  // Memory for the albedo cache (render.albedo_cache_mb, 10^6 bytes). 0, the default, is the
  // reference renderer: the scene's albedo at every sample, which every reported number and
  // test is drawn with. The cache (e.g. 256) is 1.3-2 times faster with a wider filter.
  double albedo_cache_mb = 0.0;
  IlluminationParams illumination;
  ImuParams imu;
  RtkParams rtk;
};

// Reads the whole scenario config (keys documented in lib/sim/README.md); InputError naming
// the key for any invalid value.
SimParams loadSimParams(const ConfigSection& root);
// The scenario file's parameters with the overrides (`key=value`) applied; an unknown key is an
// InputError too (what `hvio simulate` reads).
SimParams loadScenario(const std::string& path, const std::vector<std::string>& overrides);

// Sensor calibration of the simulated rig as written to the sensor.yaml files.
Calibration makeCalibration(const SimParams& params);
// The ground-truth trajectory (waypoints lifted to the scene's support height) in the
// world's gravity, originGravityMps2(params.rtk).
Trajectory makeTrajectory(const SimParams& params, const Scene& scene);
std::unique_ptr<Scene> makeScene(const SimParams& params);

// One camera's image with time stamp t_s in the middle of the exposure: as many sub-exposure
// poses, evenly spread over it, as the image motion needs (CameraRenderer::blurSamples).
cv::Mat1b renderExposure(const CameraRenderer& renderer, const Scene& scene,
                         const AlbedoCache* albedo_cache, const Illumination& illumination,
                         const Trajectory& trajectory, const SE3& T_b_c, double t_s,
                         double exposure_s, uint64_t noise_seed);

// Writes the ASL dataset to out_dir through hvio::AslWriter (nothing under out_dir until it
// is complete). progress(frames_done, frames_total) may be empty.
void simulate(const SimParams& params, const std::string& out_dir,
              const std::function<void(size_t, size_t)>& progress = {});

}  // namespace hvio::sim
