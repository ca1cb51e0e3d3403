#include "io/sensor_yaml.h"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "core/error.h"
#include "io/yaml_util.h"

namespace hvio {
namespace {

SE3 readTbs(const YAML::Node& root, const std::string& file) {
  const YAML::Node t_bs = requireKey(root, "T_BS", file);
  const int rows = yamlInt(requireKey(t_bs, "rows", file), "T_BS.rows", file);
  const int cols = yamlInt(requireKey(t_bs, "cols", file), "T_BS.cols", file);
  if (rows != 4 || cols != 4) throw InputError(file, yamlLine(t_bs), "T_BS", "must be 4x4");
  const std::vector<double> data =
      yamlDoubles(requireKey(t_bs, "data", file), "T_BS.data", file, 16);
  Mat4 T;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) T(r, c) = data[4 * r + c];
  }
  if ((T.row(3) - Eigen::RowVector4d(0.0, 0.0, 0.0, 1.0)).norm() > 1e-9) {
    throw InputError(file, yamlLine(t_bs), "T_BS.data", "last row must be [0, 0, 0, 1]");
  }
  const Mat3 R = T.topLeftCorner<3, 3>();
  if ((R.transpose() * R - Mat3::Identity()).norm() > 1e-3 || R.determinant() < 0.0) {
    throw InputError(file, yamlLine(t_bs), "T_BS.data", "rotation block is not a rotation");
  }
  return SE3(Mat3(Eigen::Quaterniond(R).normalized().toRotationMatrix()),
             Vec3(T.topRightCorner<3, 1>()));
}

double positive(const YAML::Node& node, const std::string& key, const std::string& file) {
  const double v = yamlDouble(node, key, file);
  if (!(v > 0.0)) throw InputError(file, yamlLine(node), key, "must be positive");
  return v;
}

double optionalPositive(const YAML::Node& root, const std::string& key, const std::string& file,
                        double fallback) {
  const YAML::Node node = root[key];
  return node ? positive(node, key, file) : fallback;
}

double requiredPositive(const YAML::Node& root, const std::string& key, const std::string& file) {
  return positive(requireKey(root, key, file), key, file);
}

void writeTbs(std::ostream& out, const SE3& T) {
  const Mat4 m = T.matrix();
  out << "T_BS:\n  cols: 4\n  rows: 4\n  data: [";
  for (int i = 0; i < 16; ++i) {
    out << (i ? ", " : "") << (i % 4 == 0 && i ? "\n         " : "") << m(i / 4, i % 4);
  }
  out << "]\n";
}

void writeFile(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path);
}

std::ostringstream yamlHeader(const std::string& sensor_type, const std::string& comment) {
  std::ostringstream out;
  out << std::setprecision(12);
  out << "%YAML:1.0\n# Written by hvio.\nsensor_type: " << sensor_type << "\ncomment: \"" << comment
      << "\"\n";
  return out;
}

}  // namespace

CameraCalibration readCameraSensorYaml(const std::string& path) {
  const YAML::Node root = loadYamlFile(path);
  CameraCalibration calib;
  calib.T_b_c = readTbs(root, path);
  calib.rate_hz = optionalPositive(root, "rate_hz", path, calib.rate_hz);
  const YAML::Node resolution_node = requireKey(root, "resolution", path);
  const auto resolution = yamlDoubles(resolution_node, "resolution", path, 2);
  for (const double pixels : resolution) {
    if (pixels < 1.0 || pixels != std::floor(pixels)) {
      throw InputError(path, yamlLine(resolution_node), "resolution",
                       "must be two positive whole numbers of pixels");
    }
  }
  const auto intrinsics = yamlDoubles(requireKey(root, "intrinsics", path), "intrinsics", path, 4);
  const YAML::Node model_node = root["camera_model"];
  if (model_node && yamlString(model_node, "camera_model", path) != "pinhole") {
    throw InputError(path, yamlLine(model_node), "camera_model",
                     "only 'pinhole' is supported, found '" + model_node.Scalar() + "'");
  }
  DistortionModel model = DistortionModel::kNone;
  Vec4 distortion = Vec4::Zero();
  if (const YAML::Node dm = root["distortion_model"]) {
    try {
      model = parseDistortionModel(yamlString(dm, "distortion_model", path));
    } catch (const std::invalid_argument& e) {
      throw InputError(path, yamlLine(dm), "distortion_model", e.what());
    }
  }
  if (model != DistortionModel::kNone) {
    const auto d = yamlDoubles(requireKey(root, "distortion_coefficients", path),
                               "distortion_coefficients", path, 4);
    distortion = Vec4(d[0], d[1], d[2], d[3]);
  }
  try {
    calib.model = CameraModel(static_cast<int>(resolution[0]), static_cast<int>(resolution[1]),
                              Vec4(intrinsics[0], intrinsics[1], intrinsics[2], intrinsics[3]),
                              model, distortion);
  } catch (const std::invalid_argument& e) {
    throw InputError(path, 0, "intrinsics", e.what());
  }
  return calib;
}

ImuCalibration readImuSensorYaml(const std::string& path) {
  const YAML::Node root = loadYamlFile(path);
  ImuCalibration calib;
  calib.T_b_s = readTbs(root, path);
  calib.rate_hz = optionalPositive(root, "rate_hz", path, calib.rate_hz);
  // Zero densities would make the pre-integration covariance singular.
  calib.gyro_noise_density = requiredPositive(root, "gyroscope_noise_density", path);
  calib.gyro_random_walk = requiredPositive(root, "gyroscope_random_walk", path);
  calib.accel_noise_density = requiredPositive(root, "accelerometer_noise_density", path);
  calib.accel_random_walk = requiredPositive(root, "accelerometer_random_walk", path);
  return calib;
}

RtkCalibration readRtkSensorYaml(const std::string& path) {
  const YAML::Node root = loadYamlFile(path);
  RtkCalibration calib;
  calib.p_b_antenna = readTbs(root, path).translation();
  calib.rate_hz = optionalPositive(root, "rate_hz", path, calib.rate_hz);
  if (const YAML::Node node = root["latency_s"]) {
    calib.latency_s = yamlDouble(node, "latency_s", path);
    if (!(calib.latency_s >= 0.0 && calib.latency_s <= 10.0)) {
      throw InputError(path, yamlLine(node), "latency_s", "must be within 0..10 s");
    }
  }
  return calib;
}

void writeCameraSensorYaml(const std::string& path, const CameraCalibration& calib,
                           const std::string& comment) {
  std::ostringstream out = yamlHeader("camera", comment);
  writeTbs(out, calib.T_b_c);
  const CameraModel& m = calib.model;
  const Vec4& k = m.intrinsics();
  const Vec4& d = m.distortion();
  out << "rate_hz: " << calib.rate_hz << "\nresolution: [" << m.width() << ", " << m.height()
      << "]\ncamera_model: pinhole\nintrinsics: [" << k[0] << ", " << k[1] << ", " << k[2] << ", "
      << k[3]
      << "]  # fu, fv, cu, cv\ndistortion_model: " << distortionModelName(m.distortionModel())
      << "\ndistortion_coefficients: [" << d[0] << ", " << d[1] << ", " << d[2] << ", " << d[3]
      << "]\n";
  writeFile(path, out.str());
}

void writeImuSensorYaml(const std::string& path, const ImuCalibration& calib,
                        const std::string& comment) {
  std::ostringstream out = yamlHeader("imu", comment);
  writeTbs(out, calib.T_b_s);
  out << "rate_hz: " << calib.rate_hz << "\ngyroscope_noise_density: " << calib.gyro_noise_density
      << "\ngyroscope_random_walk: " << calib.gyro_random_walk
      << "\naccelerometer_noise_density: " << calib.accel_noise_density
      << "\naccelerometer_random_walk: " << calib.accel_random_walk << "\n";
  writeFile(path, out.str());
}

void writeRtkSensorYaml(const std::string& path, const RtkCalibration& calib,
                        const std::string& comment) {
  std::ostringstream out = yamlHeader("rtk", comment);
  writeTbs(out, SE3(Quat::Identity(), calib.p_b_antenna));
  out << "rate_hz: " << calib.rate_hz << "\n";
  if (calib.latency_s > 0.0) out << "latency_s: " << calib.latency_s << "\n";
  writeFile(path, out.str());
}

}  // namespace hvio
