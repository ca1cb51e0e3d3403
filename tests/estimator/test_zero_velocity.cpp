#include "estimator/zero_velocity.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/error.h"
#include "io/config.h"
#include "test_utils.h"

namespace hvio::estimator {
namespace {

constexpr int64_t kImuPeriodNs = 5000000;  // 200 Hz

// The IMU's static limits (0.02 rad/s, 0.2 m/s^2) with a static alignment of alignment_s.
imu::ImuParams imuParams(double alignment_s) {
  imu::ImuParams p;
  p.static_duration_s = alignment_s;
  return p;
}

ZeroVelocityParams enabled() {
  ZeroVelocityParams p;
  p.enabled = true;
  return p;
}

// 200 Hz of a standing consumer MEMS IMU (noise 0.004 rad/s, 0.03 m/s^2 per sample), plus a
// vibration of the given acceleration amplitude at 50 Hz, from t = 0 to seconds.
void feedImu(ZeroVelocityDetector* detector, double seconds, double vibration_mps2 = 0.0) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int64_t k = 0; k * kImuPeriodNs <= static_cast<int64_t>(seconds * 1e9); ++k) {
    ImuSample s;
    s.t_ns = k * kImuPeriodNs;
    const double t_s = static_cast<double>(s.t_ns) * 1e-9;
    s.w_b_radps = Vec3(0.004, -0.006, 0.003) + 0.004 * Vec3(n(rng), n(rng), n(rng));
    s.a_b_mps2 = Vec3(0.1, -0.05, 9.81) + 0.03 * Vec3(n(rng), n(rng), n(rng)) +
                 Vec3(0, 0, vibration_mps2 * std::sin(2 * M_PI * 50.0 * t_s));
    detector->addImu(s);
  }
}

// A frame at t_s with `tracks` tracked features moving at speed_px_per_s (and one new one).
frontend::FrameFeatures frame(double t_s, int tracks, double speed_px_per_s) {
  frontend::FrameFeatures f;
  f.t_ns = static_cast<int64_t>(std::llround(t_s * 1e9));
  for (int i = 0; i <= tracks; ++i) {
    frontend::FeatureObservation o;
    o.id = i;
    o.age = i < tracks ? 5 : 1;
    o.velocity_px_per_s = i < tracks ? Vec2(0.6, 0.8) * speed_px_per_s : Vec2(500.0, 0.0);
    f.features.push_back(o);
  }
  return f;
}

TEST(ZeroVelocity, StandingRigIsStill) {
  ZeroVelocityDetector detector(enabled(), imuParams(0.0));
  feedImu(&detector, 1.0);
  EXPECT_TRUE(detector.still(frame(1.0, 50, 0.5)));
  EXPECT_TRUE(detector.still(frame(0.995, 50, 4.9)));
  // Frames wait for the static alignment: the IMU may be max_lag_s past them when they come.
  EXPECT_FALSE(detector.still(frame(0.6, 50, 0.5)));
  ZeroVelocityDetector late(enabled(), imuParams(0.9));
  feedImu(&late, 1.0);
  EXPECT_TRUE(late.still(frame(0.6, 50, 0.5)));
}

// Each test alone is fooled; both must agree.
TEST(ZeroVelocity, MovingImagesOrAVibratingImuAreNotStill) {
  ZeroVelocityDetector detector(enabled(), imuParams(0.0));
  feedImu(&detector, 1.0);
  // A still IMU and moving images: constant velocity.
  EXPECT_FALSE(detector.still(frame(1.0, 50, 5.5)));
  ZeroVelocityDetector vibrating(enabled(), imuParams(0.0));
  feedImu(&vibrating, 1.0, 0.5);  // spinning rotors: 0.35 m/s^2 of spread
  EXPECT_FALSE(vibrating.still(frame(1.0, 50, 0.5)));
}

TEST(ZeroVelocity, NotStillWithoutEnoughEvidence) {
  ZeroVelocityDetector detector(enabled(), imuParams(0.0));
  feedImu(&detector, 1.0);
  EXPECT_FALSE(detector.still(frame(1.0, 9, 0.5)));  // too few tracks (the new one is no track)
  ZeroVelocityDetector early(enabled(), imuParams(0.9));  // keeps the first samples
  feedImu(&early, 1.0);
  EXPECT_FALSE(early.still(frame(0.2, 50, 0.5)));  // less than window_s of IMU before it
  EXPECT_TRUE(early.still(frame(0.3, 50, 0.5)));
  EXPECT_FALSE(detector.still(frame(1.01, 50, 0.5)));  // the IMU does not reach the frame yet
  ZeroVelocityDetector off(ZeroVelocityParams(), imuParams(0.0));  // enabled: false
  feedImu(&off, 1.0);
  EXPECT_FALSE(off.still(frame(1.0, 50, 0.5)));
}

TEST(ZeroVelocity, ParamsAreReadAndChecked) {
  const Config config = Config::fromString(
      "zero_velocity: {enabled: true, window_s: 0.5, max_flow_px_per_s: 3}\n", "c.yaml");
  const ZeroVelocityParams p = loadZeroVelocityParams(config.root().child("zero_velocity"));
  EXPECT_TRUE(p.enabled);
  EXPECT_EQ(p.window_s, 0.5);
  EXPECT_EQ(p.max_flow_px_per_s, 3.0);
  for (const char* bad : {"window_s: 0", "sigma_mps: -1", "min_tracks: 0"}) {
    const Config c = Config::fromString(std::string("zero_velocity: {") + bad + "}\n", "c.yaml");
    const InputError e =
        test::expectInputError([&] { loadZeroVelocityParams(c.root().child("zero_velocity")); });
    EXPECT_NE(e.field().find(std::string(bad).substr(0, std::string(bad).find(':'))),
              std::string::npos)
        << bad;
  }
}

}  // namespace
}  // namespace hvio::estimator
