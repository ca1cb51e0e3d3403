#include "sim/simulate.h"

#include <cmath>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include "core/time.h"
#include "io/asl_writer.h"

namespace hvio::sim {
namespace {

constexpr double kDegToRad = M_PI / 180.0;
constexpr size_t kWaypointColumns = 5;  // t_s, east_m, north_m, up_m, yaw_deg

template <int N>
void getVector(const ConfigSection& section, const std::string& key,
               Eigen::Matrix<double, N, 1>* value) {
  std::vector<double> list(value->data(), value->data() + N);
  section.get(key, &list);
  if (list.size() != static_cast<size_t>(N)) {
    throw section.error(key, "expected a list of " + std::to_string(N) + " numbers");
  }
  for (int i = 0; i < N; ++i) (*value)[i] = list[i];
}

void getPositive(const ConfigSection& section, const std::string& key, double* value) {
  section.get(key, value);
  if (!(*value > 0.0)) throw section.error(key, "must be positive");
}

void getNonNegative(const ConfigSection& section, const std::string& key, double* value) {
  section.get(key, value);
  if (!(*value >= 0.0)) throw section.error(key, "must not be negative");
}

void getRange(const ConfigSection& section, const std::string& key, double lo, double hi,
              double* value) {
  section.get(key, value);
  if (!(*value >= lo && *value <= hi)) {
    throw section.error(key,
                        "must lie in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
}

// Samples per second that make a whole number of nanoseconds per sample.
int64_t periodNs(const ConfigSection& section, const std::string& key, double rate_hz) {
  const double period = 1e9 / rate_hz;
  if (std::abs(period - std::round(period)) > 1e-6) {
    throw section.error(key, "must give a whole number of nanoseconds per sample");
  }
  return static_cast<int64_t>(std::llround(period));
}

std::vector<Waypoint> loadWaypoints(const ConfigSection& section,
                                    const std::vector<Waypoint>& defaults) {
  std::vector<double> flat;
  for (const Waypoint& w : defaults) {
    flat.insert(flat.end(), {w.t_s, w.p_w_b.x(), w.p_w_b.y(), w.p_w_b.z(), w.yaw_rad / kDegToRad});
  }
  section.get("waypoints", &flat);
  const std::string key = "waypoints";
  if (flat.size() % kWaypointColumns != 0 || flat.size() < 2 * kWaypointColumns) {
    throw section.error(key,
                        "expected at least two rows of 5 numbers [t_s, east_m, north_m, "
                        "up_m, yaw_deg]");
  }
  std::vector<Waypoint> out;
  for (size_t i = 0; i < flat.size(); i += kWaypointColumns) {
    Waypoint w;
    w.t_s = flat[i];
    w.p_w_b = Vec3(flat[i + 1], flat[i + 2], flat[i + 3]);
    w.yaw_rad = flat[i + 4] * kDegToRad;
    const std::string row = "row " + std::to_string(i / kWaypointColumns + 1);
    if (out.empty() && w.t_s != 0.0) throw section.error(key, "the first waypoint must be at 0 s");
    if (!out.empty() && !(w.t_s > out.back().t_s)) {
      throw section.error(key, row + ": times must increase strictly");
    }
    if (!(w.p_w_b.z() > 0.0)) throw section.error(key, row + ": up_m must be above the ground");
    out.push_back(w);
  }
  return out;
}

void loadRig(const ConfigSection& s, StereoRigParams* rig) {
  s.get("width", &rig->width);
  s.get("height", &rig->height);
  if (rig->width < 16 || rig->width > 8192) throw s.error("width", "must lie in [16, 8192]");
  if (rig->height < 16 || rig->height > 8192) throw s.error("height", "must lie in [16, 8192]");
  getPositive(s, "rate_hz", &rig->rate_hz);
  getRange(s, "hfov_deg", 10.0, 150.0, &rig->hfov_deg);
  getVector(s, "principal_offset_px", &rig->principal_offset_px);
  getVector(s, "right_principal_offset_px", &rig->right_principal_offset_px);
  getVector(s, "distortion", &rig->distortion);
  getPositive(s, "baseline_m", &rig->baseline_m);
  getVector(s, "mount_rpy_deg", &rig->mount_rpy_deg);
  getVector(s, "lever_arm_m", &rig->lever_arm_m);
  getVector(s, "stereo_rpy_deg", &rig->stereo_rpy_deg);
  getPositive(s, "right_gain", &rig->right_gain);
}

void loadRender(const ConfigSection& s, double frame_period_s, CameraRenderParams* r) {
  getNonNegative(s, "exposure_ms", &r->exposure_ms);
  if (r->exposure_ms * 1e-3 >= frame_period_s) {
    throw s.error("exposure_ms", "must be shorter than the frame period");
  }
  getNonNegative(s, "aperture_mm", &r->aperture_mm);
  getNonNegative(s, "focus_m", &r->focus_m);
  getRange(s, "vignetting", 0.0, 0.9, &r->vignetting);
  getPositive(s, "brightness", &r->brightness);
  getNonNegative(s, "read_noise_dn", &r->read_noise_dn);
  getNonNegative(s, "shot_noise_dn", &r->shot_noise_dn);
  s.get("max_blur_samples", &r->max_blur_samples);
  if (r->max_blur_samples < 1 || r->max_blur_samples > 64) {
    throw s.error("max_blur_samples", "must lie in [1, 64]");
  }
  getPositive(s, "blur_sample_spacing_px", &r->blur_sample_spacing_px);
  s.get("threads", &r->threads);
  if (r->threads < 1 || r->threads > 256) throw s.error("threads", "must lie in [1, 256]");
}

void loadIllumination(const ConfigSection& s, IlluminationParams* p) {
  getRange(s, "gain_drift", 0.0, 0.5, &p->gain_drift);
  getPositive(s, "gain_period_s", &p->gain_period_s);
  getRange(s, "cloud_shadow_depth", 0.0, 0.9, &p->cloud_shadow_depth);
  getRange(s, "cloud_cover", 0.0, 1.0, &p->cloud_cover);
  getPositive(s, "cloud_scale_m", &p->cloud_scale_m);
  getVector(s, "wind_mps", &p->wind_mps);
}

void loadImu(const ConfigSection& s, ImuParams* p) {
  std::string model = p->model;
  s.get("model", &model);
  if (!applyImuModel(model, p)) {
    throw s.error("model", "'" + model + "' is not one of consumer_mems|adis16448");
  }
  getPositive(s, "rate_hz", &p->rate_hz);
  getNonNegative(s, "gyroscope_noise_density", &p->gyro_noise_density);
  getNonNegative(s, "gyroscope_random_walk", &p->gyro_random_walk);
  getNonNegative(s, "accelerometer_noise_density", &p->accel_noise_density);
  getNonNegative(s, "accelerometer_random_walk", &p->accel_random_walk);
  getVector(s, "gyroscope_bias_radps", &p->gyro_bias0_radps);
  getVector(s, "accelerometer_bias_mps2", &p->accel_bias0_mps2);
  s.get("noise", &p->noise);
}

// offsets: the episodes move the position (float, single); a dropout has no sigma keys.
void loadRtkEpisodes(const ConfigSection& s, bool offsets, RtkEpisodeParams* p) {
  getNonNegative(s, "episodes_per_min", &p->episodes_per_min);
  getPositive(s, "mean_duration_s", &p->mean_duration_s);
  if (!offsets) return;
  getNonNegative(s, "sigma_horizontal_m", &p->sigma_horizontal_m);
  getNonNegative(s, "sigma_vertical_m", &p->sigma_vertical_m);
}

void loadRtk(const ConfigSection& s, RtkParams* p) {
  s.get("enabled", &p->enabled);
  getPositive(s, "rate_hz", &p->rate_hz);
  getRange(s, "origin_latitude_deg", -89.0, 89.0, &p->origin_latitude_deg);
  getRange(s, "origin_longitude_deg", -180.0, 180.0, &p->origin_longitude_deg);
  getRange(s, "origin_altitude_m", -500.0, 9000.0, &p->origin_altitude_m);
  getVector(s, "lever_arm_m", &p->p_b_antenna_m);
  getNonNegative(s, "sigma_horizontal_m", &p->sigma_horizontal_m);
  getNonNegative(s, "sigma_vertical_m", &p->sigma_vertical_m);
  const ConfigSection correlated = s.child("correlated");
  getNonNegative(correlated, "sigma_horizontal_m", &p->correlated_sigma_horizontal_m);
  getNonNegative(correlated, "sigma_vertical_m", &p->correlated_sigma_vertical_m);
  getPositive(correlated, "time_s", &p->correlated_time_s);
  getRange(s, "latency_s", 0.0, 10.0, &p->latency_s);
  loadRtkEpisodes(s.child("float"), true, &p->float_episodes);
  loadRtkEpisodes(s.child("single"), true, &p->single_episodes);
  loadRtkEpisodes(s.child("dropout"), false, &p->dropouts);
  s.get("noise", &p->noise);
}

void loadVibration(const ConfigSection& s, VibrationParams* p) {
  getNonNegative(s, "amplitude_m", &p->amplitude_m);
  getNonNegative(s, "amplitude_rad", &p->amplitude_rad);
  s.get("frequencies_hz", &p->frequencies_hz);
  for (double f : p->frequencies_hz) {
    if (!(f > 0.0)) throw s.error("frequencies_hz", "frequencies must be positive");
  }
  getNonNegative(s, "spinup_s", &p->spinup_s);
  getPositive(s, "ramp_s", &p->ramp_s);
}

Mat3 rpyToRotation(const Vec3& rpy_deg) {
  const Vec3 rpy = rpy_deg * kDegToRad;
  return (Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()))
      .toRotationMatrix();
}

CameraModel makeCameraModel(const StereoRigParams& rig, const Vec2& principal_offset_px) {
  const double f = 0.5 * rig.width / std::tan(0.5 * rig.hfov_deg * kDegToRad);
  const Vec2 offset = principal_offset_px * (rig.width / 640.0);
  return CameraModel(
      rig.width, rig.height,
      Vec4(f, f, 0.5 * (rig.width - 1) + offset.x(), 0.5 * (rig.height - 1) + offset.y()),
      DistortionModel::kRadTan, rig.distortion);
}

// Image time stamps are these multiples of the IMU period, so every frame has an IMU sample.
int64_t ratio(const ConfigSection& section, const std::string& key, int64_t period_ns,
              int64_t imu_period_ns) {
  if (period_ns % imu_period_ns != 0) {
    throw section.error(key, "must divide the IMU rate (imu.rate_hz) exactly");
  }
  return period_ns / imu_period_ns;
}

const std::vector<std::pair<std::string, SceneType>> kSceneNames = {
    {"helipad", SceneType::kHelipad}, {"asphalt", SceneType::kAsphalt}, {"lawn", SceneType::kLawn}};
const std::vector<std::pair<std::string, ReliefIntersection>> kIntersectionNames = {
    {"march", ReliefIntersection::kMarch}, {"exact", ReliefIntersection::kExact}};

// simulation.yaml beside mav0/: the settings that tell datasets of one scenario apart, under
// their scenario keys, and the renderer (the two are not interchangeable for results).
std::string simulationRecord(const SimParams& params, double duration_s) {
  std::ostringstream out;
  out << "# written by hvio simulate (keys: lib/sim/README.md)\n"
      << "scene: " << enumName(kSceneNames, params.scene) << "\nseed: " << params.seed
      << "\nduration_s: " << fmt::format("{}", duration_s)  // shortest exact form
      << "\ncamera: {width: " << params.rig.width << ", height: " << params.rig.height
      << "}\nscene_texture: {size: " << params.scene_params.texture_size << "}\n";
  if (params.scene == SceneType::kLawn) {
    out << "lawn: {intersection: "
        << enumName(kIntersectionNames, params.scene_params.lawn_intersection) << "}\n";
  }
  out << "# reference (the default): the scene's albedo at every sample; albedo_cache: faster\n"
      << "renderer: " << (params.albedo_cache_mb > 0.0 ? "albedo_cache" : "reference") << "\n";
  return out.str();
}

}  // namespace

cv::Mat1b renderExposure(const CameraRenderer& renderer, const Scene& scene,
                         const AlbedoCache* albedo_cache, const Illumination& illumination,
                         const Trajectory& trajectory, const SE3& T_b_c, double t_s,
                         double exposure_s, uint64_t noise_seed) {
  auto pose = [&](double t) {
    const TrajectoryPoint p = trajectory.evaluate(t);
    return SE3(p.q_w_b, p.p_w_b) * T_b_c;
  };
  const int n = exposure_s > 0.0 ? renderer.blurSamples(scene, pose(t_s - 0.5 * exposure_s),
                                                        pose(t_s + 0.5 * exposure_s))
                                 : 1;
  std::vector<SE3> T_w_c;
  T_w_c.reserve(n);
  for (int j = 0; j < n; ++j) T_w_c.push_back(pose(t_s + ((j + 0.5) / n - 0.5) * exposure_s));
  return renderer.render(scene, albedo_cache, illumination, T_w_c, t_s, noise_seed);
}

SimParams loadSimParams(const ConfigSection& root) {
  SimParams p;
  int seed = static_cast<int>(p.seed);
  root.get("seed", &seed);
  if (seed < 0) throw root.error("seed", "must not be negative");
  p.seed = static_cast<uint64_t>(seed);
  getNonNegative(root, "duration_s", &p.duration_s);
  getNonNegative(root, "start_time_s", &p.start_time_s);
  root.getEnum<SceneType>("scene", kSceneNames, &p.scene);
  const ConfigSection scene = root.child("scene_texture");
  scene.get("size", &p.scene_params.texture_size);
  const int size = p.scene_params.texture_size;
  if (size < 64 || size > 8192 || (size & (size - 1)) != 0) {
    throw scene.error("size", "must be a power of two in [64, 8192]");
  }
  root.child("lawn").getEnum<ReliefIntersection>("intersection", kIntersectionNames,
                                                 &p.scene_params.lawn_intersection);
  const ConfigSection trajectory = root.child("trajectory");
  p.waypoints = loadWaypoints(trajectory, p.waypoints);
  loadVibration(trajectory.child("vibration"), &p.vibration);
  loadRig(root.child("camera"), &p.rig);
  loadRender(root.child("render"), 1.0 / p.rig.rate_hz, &p.render);
  getRange(root.child("render"), "albedo_cache_mb", 0.0, 1e6, &p.albedo_cache_mb);
  loadIllumination(root.child("illumination"), &p.illumination);
  loadImu(root.child("imu"), &p.imu);
  loadRtk(root.child("rtk"), &p.rtk);
  const int64_t imu_period = periodNs(root.child("imu"), "rate_hz", p.imu.rate_hz);
  ratio(root.child("camera"), "rate_hz", periodNs(root.child("camera"), "rate_hz", p.rig.rate_hz),
        imu_period);
  ratio(root.child("rtk"), "rate_hz", periodNs(root.child("rtk"), "rate_hz", p.rtk.rate_hz),
        imu_period);
  return p;
}

SimParams loadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  const Config config = Config::fromFile(path, overrides);
  SimParams params = loadSimParams(config.root());
  config.checkAllKeysUsed();
  return params;
}

Calibration makeCalibration(const SimParams& params) {
  const StereoRigParams& rig = params.rig;
  // Downward camera: x_c = -y_b (right), y_c = -x_b (image down = backwards), z_c = -z_b.
  Mat3 R_b_nominal;
  R_b_nominal << 0, -1, 0, -1, 0, 0, 0, 0, -1;
  const Mat3 R_b_c0 = R_b_nominal * rpyToRotation(rig.mount_rpy_deg);
  const Mat3 R_b_c1 = R_b_c0 * rpyToRotation(rig.stereo_rpy_deg);
  Calibration calib;
  calib.cam0.model = makeCameraModel(rig, rig.principal_offset_px);
  calib.cam0.T_b_c = SE3(R_b_c0, rig.lever_arm_m);
  calib.cam0.rate_hz = rig.rate_hz;
  calib.cam1.model = makeCameraModel(rig, rig.right_principal_offset_px);
  calib.cam1.T_b_c = SE3(R_b_c1, Vec3(rig.lever_arm_m + R_b_c0 * Vec3(rig.baseline_m, 0, 0)));
  calib.cam1.rate_hz = rig.rate_hz;
  calib.imu.rate_hz = params.imu.rate_hz;
  calib.imu.gyro_noise_density = params.imu.gyro_noise_density;
  calib.imu.gyro_random_walk = params.imu.gyro_random_walk;
  calib.imu.accel_noise_density = params.imu.accel_noise_density;
  calib.imu.accel_random_walk = params.imu.accel_random_walk;
  if (params.rtk.enabled) {
    RtkCalibration rtk;
    rtk.p_b_antenna = params.rtk.p_b_antenna_m;
    rtk.rate_hz = params.rtk.rate_hz;
    rtk.latency_s = params.rtk.noise ? params.rtk.latency_s : 0.0;
    calib.rtk = rtk;
  }
  return calib;
}

std::unique_ptr<Scene> makeScene(const SimParams& params) {
  return Scene::create(params.scene, params.scene_params, params.seed);
}

Trajectory makeTrajectory(const SimParams& params, const Scene& scene) {
  std::vector<Waypoint> waypoints = params.waypoints;
  for (Waypoint& w : waypoints) w.p_w_b.z() += scene.supportHeight();
  return Trajectory(waypoints, params.vibration, originGravityMps2(params.rtk), params.seed);
}

void simulate(const SimParams& params, const std::string& out_dir,
              const std::function<void(size_t, size_t)>& progress) {
  const Calibration calib = makeCalibration(params);
  const std::unique_ptr<Scene> scene = makeScene(params);
  const Trajectory trajectory = makeTrajectory(params, *scene);
  const Illumination illumination(params.illumination, params.seed);
  const CameraRenderer left(calib.cam0.model, params.render, 1.0);
  const CameraRenderer right(calib.cam1.model, params.render, params.rig.right_gain);
  // Both cameras and all frames share the cache: they see the same ground.
  std::unique_ptr<AlbedoCache> albedo_cache;
  if (params.albedo_cache_mb > 0.0) {
    albedo_cache =
        std::make_unique<AlbedoCache>(*scene, static_cast<size_t>(params.albedo_cache_mb * 1e6));
  }
  ImuSimulator imu(params.imu, trajectory.gravityMps2(), params.seed);
  RtkSimulator rtk(params.rtk, params.seed);

  const int64_t imu_period_ns = std::llround(1e9 / params.imu.rate_hz);
  const int64_t frame_every = std::llround(1e9 / params.rig.rate_hz) / imu_period_ns;
  const int64_t rtk_every = std::llround(1e9 / params.rtk.rate_hz) / imu_period_ns;
  const double duration_s = params.duration_s > 0.0 ? params.duration_s : trajectory.endTime();
  // The epsilon keeps 4.35 s * 200 Hz = 869.99999... from dropping the last sample.
  const int64_t num_imu =
      static_cast<int64_t>(std::floor(duration_s * params.imu.rate_hz + 1e-6)) + 1;
  const size_t num_frames = static_cast<size_t>((num_imu - 1) / frame_every + 1);
  const int64_t t0_ns = secondsToNs(params.start_time_s);
  const double exposure_s = params.render.exposure_ms * 1e-3;
  spdlog::info("simulating {:.1f} s: {} stereo frames {}x{}, {} IMU samples", duration_s,
               num_frames, params.rig.width, params.rig.height, num_imu);

  AslWriter writer(out_dir, calib);
  writer.addRootFile("simulation.yaml", simulationRecord(params, duration_s));
  size_t frames_done = 0;
  for (int64_t k = 0; k < num_imu; ++k) {
    const int64_t t_ns = t0_ns + k * imu_period_ns;
    const double t_s = nsToSeconds(k * imu_period_ns);
    const TrajectoryPoint truth = trajectory.evaluate(t_s);
    NavState state;
    state.t_ns = t_ns;
    state.p_w_b = truth.p_w_b;
    state.q_w_b = truth.q_w_b;
    state.v_w_b = truth.v_w_b;
    state.bias_gyro_radps = imu.gyroBias();
    state.bias_accel_mps2 = imu.accelBias();
    writer.addGroundTruth(state);
    writer.addImu(imu.measure(t_ns, truth));
    if (params.rtk.enabled && k % rtk_every == 0) {
      if (const std::optional<RtkSample> row = rtk.measure(t_ns, truth)) writer.addRtk(*row);
    }
    if (k % frame_every != 0) continue;

    // Noise streams differ per sample index and camera (k < 1000003 / 2 for any scenario).
    const uint64_t noise_seed = params.seed * 1000003ull + static_cast<uint64_t>(k) * 2;
    StereoFrame frame;
    frame.t_ns = t_ns;
    frame.left = renderExposure(left, *scene, albedo_cache.get(), illumination, trajectory,
                                calib.cam0.T_b_c, t_s, exposure_s, noise_seed);
    frame.right = renderExposure(right, *scene, albedo_cache.get(), illumination, trajectory,
                                 calib.cam1.T_b_c, t_s, exposure_s, noise_seed + 1);
    writer.addStereoFrame(frame);
    ++frames_done;
    if (progress) progress(frames_done, num_frames);
  }
  writer.finish();
}

}  // namespace hvio::sim
