// Sliding-window back end: time per addFrame (prediction, triangulation, the Ceres solve of
// window_size + 1 frames, outlier rejection and the slide, marginalization included), one
// thread, fixed and dynamic pixel deviation. Input: the simulated vertical take-off
// (configs/sim/vertical_takeoff.yaml, seed 3) through the front end, simulated once into a
// temporary folder; the window is seeded from the truth after a 1 m climb and restarted when
// the flight ends.
#include <benchmark/benchmark.h>

#include <opencv2/core/utility.hpp>

#include "backend/sim_vio.h"
#include "test_utils.h"

namespace {

using hvio::backend::PixelDeviationMode;

const hvio::test::SimFlight& flight() {
  static const hvio::test::TempDir tmp;
  static const hvio::test::SimFlight f =
      hvio::test::simulateFlight("configs/sim/vertical_takeoff.yaml", {"seed=3"}, tmp / "vt");
  return f;
}

void backendAddFrame(benchmark::State& state) {
  cv::setNumThreads(1);
  const hvio::test::SimFlight& f = flight();
  const hvio::backend::BackendParams params;
  hvio::backend::PixelDeviationParams pixel_deviation;
  pixel_deviation.mode = state.range(0) ? PixelDeviationMode::kDynamic : PixelDeviationMode::kFixed;
  const size_t first = hvio::test::seedStart(f, 1.0);
  std::unique_ptr<hvio::backend::SlidingWindow> vio;
  size_t k = f.frames.size();
  const auto restart = [&] {
    std::vector<hvio::init::WindowFrame> window;
    k = hvio::test::seedWindow(f, first, params.window_size, &window);
    vio = std::make_unique<hvio::backend::SlidingWindow>(params, pixel_deviation, f.calibration,
                                                         f.g_w);
    vio->initialize(std::move(window));
  };
  double residuals = 0.0;
  int64_t solves = 0;
  for (auto _ : state) {
    if (k >= f.frames.size()) {
      state.PauseTiming();
      restart();
      state.ResumeTiming();
    }
    benchmark::DoNotOptimize(vio->addFrame(f.frames[k].t_ns, f.frames[k], f.imu));
    residuals += vio->lastSolve().stereo_residuals + vio->lastSolve().temporal_residuals;
    ++solves;
    ++k;
  }
  state.counters["visual_residuals"] =
      residuals / static_cast<double>(std::max<int64_t>(solves, 1));
  state.SetLabel(state.range(0) ? "dynamic" : "fixed 1.5 px");
}
BENCHMARK(backendAddFrame)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
