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

// Bounds, for every weighting. The seed is the truth, so all error is the estimator's over the
// ~13 s after the seed: a VINS-Fusion-class stereo VIO drifts 1-2 % of its path (a few metres
// here: a few centimetres), and the window's errors of depth and attitude add a few centimetres
// more. 0.25 m is 5x that and is exceeded by any broken part: a wrong prior (a first version
// that marginalized the held gauge block reached 0.8 m), scale or gravity errors, or a tilt of
// 1 degree (0.17 m/s^2 of gravity error, 14 m over 13 s if the IMU took over). The IMU-only
// dead reckoning from the same (true) seed drifts ~0.7 m over the span; VIO must stay below a
// quarter of it. On the vertical take-off drawn with the albedo cache instead of the
// reference renderer (tests/sim_dataset.h) the dynamic deviation's largest error is 0.269 m,
// over the bound, and fixed 1.5 px stays at 0.101 m: the direction of docs/results.md's take-off
// results, where the dynamic deviation loses to the fixed one.
constexpr double kMaxErrorM = 0.25;
constexpr double kFractionOfImuOnly = 0.25;

PixelDeviationParams mode(PixelDeviationMode m) {
  PixelDeviationParams p;
  p.mode = m;
  return p;
}

TEST(SlidingWindowOnSimulation, VerticalTakeoffEveryWeighting) {
  const test::TempDir tmp;
  const test::SimFlight flight =
      test::simulateFlight("configs/sim/vertical_takeoff.yaml", {"seed=3"}, tmp / "vt");
  const VioErrors fixed =
      test::runVio(flight, BackendParams(), mode(PixelDeviationMode::kFixed), kClimbM);
  const VioErrors dynamic =
      test::runVio(flight, BackendParams(), mode(PixelDeviationMode::kDynamic), kClimbM);
  const VioErrors predicted =
      test::runVio(flight, BackendParams(), mode(PixelDeviationMode::kPredicted), kClimbM);
  test::printErrors("vertical_takeoff fixed 1.5 px", fixed);
  test::printErrors("vertical_takeoff dynamic", dynamic);
  test::printErrors("vertical_takeoff predicted", predicted);
  for (const VioErrors& e : {fixed, dynamic, predicted}) {
    ASSERT_GT(e.frames, 200);
    EXPECT_LT(e.max_m, kMaxErrorM);
    EXPECT_LT(e.final_m, kFractionOfImuOnly * e.imu_only_final_m);
  }
}

TEST(SlidingWindowOnSimulation, ObliqueTakeoffEveryWeighting) {
  const test::TempDir tmp;
  const test::SimFlight flight =
      test::simulateFlight("configs/sim/oblique_takeoff.yaml", {"seed=3"}, tmp / "ob");
  const VioErrors fixed =
      test::runVio(flight, BackendParams(), mode(PixelDeviationMode::kFixed), kClimbM);
  const VioErrors dynamic =
      test::runVio(flight, BackendParams(), mode(PixelDeviationMode::kDynamic), kClimbM);
  const VioErrors predicted =
      test::runVio(flight, BackendParams(), mode(PixelDeviationMode::kPredicted), kClimbM);
  test::printErrors("oblique_takeoff fixed 1.5 px", fixed);
  test::printErrors("oblique_takeoff dynamic", dynamic);
  test::printErrors("oblique_takeoff predicted", predicted);
  // Looser than the vertical take-off, for a measured reason: over the helipad's smooth apron
  // at 4-8 m the front end matches only 2-8 stereo pairs per frame here (40 and more in the
  // vertical take-off), so the window's scale and height rest mostly on the IMU and the drift
  // grows with the 11 m path (measured 3.2-3.4 % of it, 0.36-0.38 m at the end, mostly in
  // height during the hover). Bounds: 5 % of the path at any time (the upper end of what a
  // VINS-Fusion-class estimator drifts, and below the 14 % the IMU alone reaches over the
  // same span), and half of the IMU-only error at the end.
  for (const VioErrors& e : {fixed, dynamic, predicted}) {
    ASSERT_GT(e.frames, 200);
    EXPECT_LT(e.max_m, 0.05 * e.path_m);
    EXPECT_LT(e.final_m, 0.5 * e.imu_only_final_m);
  }
}

}  // namespace
}  // namespace hvio::backend
