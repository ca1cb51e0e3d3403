// End to end on simulated take-offs: the front end's tracks, the window seeded from the ground
// truth at the first window of keyframes after a climb of 1 m (paper IV.A starts VIO at a
// pre-set height), then addFrame over the rest of the flight.
#include <gtest/gtest.h>

#include "sim_vio.h"
#include "test_utils.h"

namespace hvio::backend {
namespace {

using test::VioErrors;

constexpr double kClimbM = 1.0;

// Bounds, for either weighting. The seed is the truth, so all error is the estimator's over the
// ~13 s after the seed: a VINS-Fusion-class stereo VIO drifts 1-2 % of its path (a few metres
// here: a few centimetres), and the window's errors of depth and attitude add a few centimetres
// more. 0.25 m is 5x that and is exceeded by any broken part: a wrong prior (a first version
// that marginalized the held gauge block reached 0.8 m), scale or gravity errors, or a tilt of
// 1 degree (0.17 m/s^2 of gravity error, 14 m over 13 s if the IMU took over). The IMU-only
// dead reckoning from the same (true) seed drifts ~0.7 m over the span; VIO must stay below a
// quarter of it.
constexpr double kMaxErrorM = 0.25;
constexpr double kFractionOfImuOnly = 0.25;

PixelDeviationParams mode(PixelDeviationMode m) {
  PixelDeviationParams p;
  p.mode = m;
  return p;
}

TEST(SlidingWindowOnSimulation, VerticalTakeoffFixedAndDynamic) {
  const test::TempDir tmp;
  const test::SimFlight flight =
      test::simulateFlight("configs/sim/vertical_takeoff.yaml", {"seed=3"}, tmp / "vt");
  const VioErrors fixed =
      test::runVio(flight, BackendParams(), mode(PixelDeviationMode::kFixed), kClimbM);
  const VioErrors dynamic =
      test::runVio(flight, BackendParams(), mode(PixelDeviationMode::kDynamic), kClimbM);
  test::printErrors("vertical_takeoff fixed 1.5 px", fixed);
  test::printErrors("vertical_takeoff dynamic", dynamic);
  for (const VioErrors& e : {fixed, dynamic}) {
    ASSERT_GT(e.frames, 200);
    EXPECT_LT(e.max_m, kMaxErrorM);
    EXPECT_LT(e.final_m, kFractionOfImuOnly * e.imu_only_final_m);
  }
}

}  // namespace
}  // namespace hvio::backend
