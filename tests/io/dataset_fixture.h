// A small ASL dataset written by AslWriter into a temporary folder, for reader tests.
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "core/calibration.h"
#include "io/asl_writer.h"
#include "test_utils.h"

namespace hvio::test {

inline Calibration smallCalibration() {
  Calibration calib;
  const CameraModel model(64, 40, Vec4(50.0, 51.0, 32.0, 20.0), DistortionModel::kRadTan,
                          Vec4(-0.1, 0.01, 0.001, -0.002));
  calib.cam0 = {model, SE3(expQuat(Vec3(M_PI, 0.0, 0.05)), Vec3(0.05, 0.0, -0.02)), 20.0};
  calib.cam1 = {model, SE3(expQuat(Vec3(M_PI, 0.0, 0.05)), Vec3(-0.05, 0.0, -0.02)), 20.0};
  calib.rtk = RtkCalibration{Vec3(0.0, 0.1, 0.3), 10.0};
  return calib;
}

// 6 frames at 20 Hz, IMU at 200 Hz, RTK at 10 Hz, ground truth at 200 Hz, from t0.
struct SmallDataset {
  static constexpr int64_t kT0Ns = 1'000'000'000'000;
  static constexpr int64_t kImuPeriodNs = 5'000'000;
  static constexpr int kFrames = 6;

  explicit SmallDataset(const std::string& dir) : root(dir), calibration(smallCalibration()) {
    AslWriter writer(root, calibration);
    cv::RNG rng(1);
    for (int i = 0; i <= 10 * (kFrames - 1); ++i) {
      const int64_t t_ns = kT0Ns + i * kImuPeriodNs;
      ImuSample imu{t_ns, Vec3(0.01 * i, -0.02, 0.03), Vec3(0.1, 0.2, 9.81 + 0.001 * i)};
      writer.addImu(imu);
      NavState gt;
      gt.t_ns = t_ns;
      gt.p_w_b = Vec3(0.0, 0.0, 0.001 * i);
      gt.v_w_b = Vec3(0.0, 0.0, 0.2);
      writer.addGroundTruth(gt);
      if (i % 20 == 0) {
        writer.addRtk({t_ns, 22.5 + 1e-7 * i, 113.9, 10.0 + 0.001 * i, 4, Vec3(0.01, 0.01, 0.02)});
      }
      if (i % 10 == 0) {
        StereoFrame frame{t_ns, cv::Mat(40, 64, CV_8UC1), cv::Mat(40, 64, CV_8UC1)};
        rng.fill(frame.left, cv::RNG::UNIFORM, 0, 255);
        rng.fill(frame.right, cv::RNG::UNIFORM, 0, 255);
        writer.addStereoFrame(frame);
      }
    }
    writer.finish();
  }

  std::string file(const std::string& relative) const { return root + "/mav0/" + relative; }

  std::string root;
  Calibration calibration;
};

}  // namespace hvio::test
