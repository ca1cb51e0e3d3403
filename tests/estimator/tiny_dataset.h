// A tiny ASL dataset for pipeline tests, written with AslWriter: a 320x200 stereo pair of a
// textured plane drifting slowly at 20 Hz, and the IMU of a body at rest (tilted) at 200 Hz.
#pragma once

#include <string>

#include "core/lie.h"
#include "core/time.h"
#include "frontend/synthetic_images.h"
#include "io/asl_writer.h"

namespace hvio::test {

struct TinyDataset {
  static constexpr int64_t kT0Ns = 1'700'000'000'000'000'000;
  static constexpr int64_t kImuPeriodNs = 5'000'000;
  static constexpr int64_t kFramePeriodNs = 50'000'000;
  int frames = 0;
  int imu_samples = 0;
};

// duration_s of data; the first frame comes frame_offset_ns after the first IMU sample.
inline TinyDataset writeTinyDataset(const std::string& dir, double duration_s,
                                    int64_t frame_offset_ns = 0) {
  const cv::Size image(320, 200);
  Calibration calib = pinholeStereo(image, 200.0, 0.1);
  AslWriter writer(dir, calib);
  TinyDataset info;
  const int64_t end_ns = TinyDataset::kT0Ns + secondsToNs(duration_s);
  const Quat q_w_b = expQuat(Vec3(0.03, -0.02, 0.0));
  for (int64_t t = TinyDataset::kT0Ns; t <= end_ns; t += TinyDataset::kImuPeriodNs) {
    ImuSample s;
    s.t_ns = t;
    s.a_b_mps2 = q_w_b.conjugate() * Vec3(0, 0, 9.81);
    writer.addImu(s);
    ++info.imu_samples;
  }
  const cv::Mat texture = makeTexture(cv::Size(400, 260), 5);
  for (int64_t t = TinyDataset::kT0Ns + frame_offset_ns; t <= end_ns;
       t += TinyDataset::kFramePeriodNs) {
    StereoFrame f;
    f.t_ns = t;
    const double shift = 0.5 * info.frames;
    f.left = warpView(texture, affine(image, 0.0, -20.0 + shift, -20.0), image);
    f.right = warpView(texture, affine(image, 0.0, -30.0 + shift, -20.0), image);
    writer.addStereoFrame(f);
    ++info.frames;
  }
  writer.finish();
  return info;
}

}  // namespace hvio::test
