#include <gtest/gtest.h>

#include "core/error.h"
#include "io/sensor_yaml.h"
#include "test_utils.h"

namespace hvio {
namespace {

// EuRoC MH_01 cam0/sensor.yaml as distributed (OpenCV-style directive, comments, CRLF-free).
constexpr const char* kEurocCam0 = R"(%YAML:1.0
# General sensor definitions.
sensor_type: camera
comment: VI-Sensor cam0 (MT9M034)

# Sensor extrinsics wrt. the body-frame.
T_BS:
  cols: 4
  rows: 4
  data: [0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975,
         0.999557249008, 0.0149672133247, 0.025715529948, -0.064676986768,
        -0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949,
         0.0, 0.0, 0.0, 1.0]

# Camera specific definitions.
rate_hz: 20
resolution: [752, 480]
camera_model: pinhole
intrinsics: [458.654, 457.296, 367.215, 248.375] #fu, fv, cu, cv
distortion_model: radial-tangential
distortion_coefficients: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]
)";

constexpr const char* kEurocImu = R"(%YAML:1.0
#Default imu sensor yaml file
sensor_type: imu
comment: VI-Sensor IMU (ADIS16448) IMU0

# Sensor extrinsics wrt. the body-frame.
T_BS:
  cols: 4
  rows: 4
  data: [1.0, 0.0, 0.0, 0.0,
         0.0, 1.0, 0.0, 0.0,
         0.0, 0.0, 1.0, 0.0,
         0.0, 0.0, 0.0, 1.0]
rate_hz: 200

# inertial sensor noise model parameters (static)
gyroscope_noise_density: 1.6968e-04     # [ rad / s / sqrt(Hz) ]   ( gyro "white noise" )
gyroscope_random_walk: 1.9393e-05       # [ rad / s^2 / sqrt(Hz) ] ( gyro bias diffusion )
accelerometer_noise_density: 2.0000e-3  # [ m / s^2 / sqrt(Hz) ]   ( accel "white noise" )
accelerometer_random_walk: 3.0000e-3    # [ m / s^3 / sqrt(Hz) ].  ( accel bias diffusion )
)";

TEST(SensorYaml, ReadsEurocCamera) {
  test::TempDir tmp;
  test::writeText(tmp / "sensor.yaml", kEurocCam0);
  const CameraCalibration cam = readCameraSensorYaml(tmp / "sensor.yaml");
  EXPECT_EQ(cam.model.width(), 752);
  EXPECT_EQ(cam.model.height(), 480);
  EXPECT_DOUBLE_EQ(cam.model.fu(), 458.654);
  EXPECT_EQ(cam.model.distortionModel(), DistortionModel::kRadTan);
  EXPECT_DOUBLE_EQ(cam.model.distortion()[0], -0.28340811);
  EXPECT_NEAR(cam.T_b_c.translation().x(), -0.0216401454975, 1e-12);
  EXPECT_DOUBLE_EQ(cam.rate_hz, 20.0);
}

TEST(SensorYaml, ReadsEurocImu) {
  test::TempDir tmp;
  test::writeText(tmp / "sensor.yaml", kEurocImu);
  const ImuCalibration imu = readImuSensorYaml(tmp / "sensor.yaml");
  EXPECT_DOUBLE_EQ(imu.gyro_noise_density, 1.6968e-04);
  EXPECT_DOUBLE_EQ(imu.accel_random_walk, 3.0e-3);
  EXPECT_DOUBLE_EQ(imu.rate_hz, 200.0);
}

TEST(SensorYaml, MissingTbsNamesTheField) {
  test::TempDir tmp;
  std::string text = kEurocImu;
  text.replace(text.find("T_BS:"), 5, "T_XX:");
  test::writeText(tmp / "sensor.yaml", text);
  {
    const InputError e = test::expectInputError([&] { readImuSensorYaml(tmp / "sensor.yaml"); });
    EXPECT_EQ(e.field(), "T_BS");
    EXPECT_NE(std::string(e.what()).find("missing"), std::string::npos);
  }
}

TEST(SensorYaml, BadValuesNameFieldAndLine) {
  test::TempDir tmp;
  std::string text = kEurocCam0;
  text.replace(text.find("[752, 480]"), 10, "[752, abc]");
  test::writeText(tmp / "sensor.yaml", text);
  {
    const InputError e = test::expectInputError([&] { readCameraSensorYaml(tmp / "sensor.yaml"); });
    EXPECT_EQ(e.field(), "resolution");
    EXPECT_EQ(e.line(), 17);  // the resolution line of kEurocCam0
  }
  text = kEurocCam0;
  text.replace(text.find("radial-tangential"), 17, "fov");
  test::writeText(tmp / "sensor.yaml", text);
  EXPECT_THROW(readCameraSensorYaml(tmp / "sensor.yaml"), InputError);
  text = kEurocCam0;
  text.replace(text.find("0.0148655429818"), 15, "5.0");
  test::writeText(tmp / "sensor.yaml", text);
  EXPECT_THROW(readCameraSensorYaml(tmp / "sensor.yaml"), InputError);  // not a rotation
  test::writeText(tmp / "sensor.yaml", "T_BS: [1, 2\n");
  EXPECT_THROW(readCameraSensorYaml(tmp / "sensor.yaml"), InputError);  // invalid YAML
  EXPECT_THROW(readCameraSensorYaml(tmp / "absent.yaml"), InputError);
}

TEST(SensorYaml, RejectsPhysicallyImpossibleValues) {
  test::TempDir tmp;
  const auto expectField = [&](const std::string& text, const char* field, const char* kind) {
    test::writeText(tmp / "sensor.yaml", text);
    const InputError e = test::expectInputError([&] {
      if (std::string(kind) == "imu") {
        readImuSensorYaml(tmp / "sensor.yaml");
      } else {
        readCameraSensorYaml(tmp / "sensor.yaml");
      }
    });
    EXPECT_EQ(e.field(), field) << text;
  };
  const auto replaced = [](std::string text, const std::string& from, const std::string& to) {
    text.replace(text.find(from), from.size(), to);
    return text;
  };
  expectField(replaced(kEurocImu, "1.6968e-04", "0.0"), "gyroscope_noise_density", "imu");
  expectField(replaced(kEurocImu, "3.0000e-3 ", "-3.0e-3 "), "accelerometer_random_walk", "imu");
  expectField(replaced(kEurocImu, "rate_hz: 200", "rate_hz: 0"), "rate_hz", "imu");
  expectField(replaced(kEurocCam0, "[752, 480]", "[752.5, 480]"), "resolution", "camera");
  expectField(replaced(kEurocCam0, "0.0, 0.0, 0.0, 1.0]", "0.0, 0.0, 1.0, 1.0]"), "T_BS.data",
              "camera");
}

TEST(SensorYaml, WriteReadRoundTrip) {
  test::TempDir tmp;
  CameraCalibration cam;
  cam.model = CameraModel(640, 400, Vec4(400.5, 401.5, 319.5, 199.5), DistortionModel::kEquidistant,
                          Vec4(0.01, -0.002, 0.0003, -0.00004));
  cam.T_b_c = SE3(expQuat(Vec3(3.0, 0.1, -0.05)), Vec3(0.05, -0.01, -0.03));
  writeCameraSensorYaml(tmp / "cam.yaml", cam, "test");
  const CameraCalibration back = readCameraSensorYaml(tmp / "cam.yaml");
  EXPECT_EQ(back.model.distortionModel(), DistortionModel::kEquidistant);
  EXPECT_LT((back.model.distortion() - cam.model.distortion()).norm(), 1e-12);
  EXPECT_LT((back.T_b_c.matrix() - cam.T_b_c.matrix()).norm(), 1e-10);
}

// rtk0/sensor.yaml's latency_s is optional (0), written only when set, and checked.
TEST(SensorYaml, RtkLatencyRoundTripsAndIsChecked) {
  test::TempDir tmp;
  RtkCalibration rtk;
  rtk.p_b_antenna = Vec3(-0.06, 0.0, 0.16);
  writeRtkSensorYaml(tmp / "rtk.yaml", rtk, "test");
  EXPECT_EQ(readRtkSensorYaml(tmp / "rtk.yaml").latency_s, 0.0);
  rtk.latency_s = 0.125;
  writeRtkSensorYaml(tmp / "rtk.yaml", rtk, "test");
  const RtkCalibration back = readRtkSensorYaml(tmp / "rtk.yaml");
  EXPECT_EQ(back.latency_s, 0.125);
  EXPECT_LT((back.p_b_antenna - rtk.p_b_antenna).norm(), 1e-12);
  for (const char* bad : {"-0.1", "11", "soon"}) {
    std::string text = test::readText(tmp / "rtk.yaml");
    text.replace(text.find("0.125"), 5, bad);
    test::writeText(tmp / "bad.yaml", text);
    const InputError e = test::expectInputError([&] { readRtkSensorYaml(tmp / "bad.yaml"); });
    EXPECT_EQ(e.field(), "latency_s") << bad;
    EXPECT_NE(e.file().find("bad.yaml"), std::string::npos);
  }
}

}  // namespace
}  // namespace hvio
