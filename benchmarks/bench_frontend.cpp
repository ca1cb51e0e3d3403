// Front-end time per stereo frame (detection, temporal and stereo KLT with forward-backward
// checks, RANSAC, keyframe choice) at 640x400 and 1280x800, one thread. Input: views of a
// random texture through a smooth motion (translation + rotation) played back and forth so the
// tracker always sees continuous motion; the stereo pair differs by a 12 px disparity.
#include <benchmark/benchmark.h>

#include <opencv2/core/utility.hpp>

#include "frontend/feature_tracker.h"
#include "frontend/synthetic_images.h"

namespace {

using hvio::StereoFrame;

std::vector<StereoFrame> makeSequence(cv::Size image, int frames) {
  const cv::Mat texture =
      hvio::test::makeTexture(image + cv::Size(image.width / 4, image.height / 4), 5);
  std::vector<StereoFrame> out;
  const double scale = image.width / 640.0;  // same motion in degrees at both resolutions
  for (int k = 0; k < frames; ++k) {
    const double tx = -image.width / 8.0 + 2.0 * scale * k;
    const double ty = -image.height / 8.0 + 1.0 * scale * k;
    const double angle = 0.002 * k;
    StereoFrame f;
    f.left = hvio::test::warpView(texture, hvio::test::affine(image, angle, tx, ty), image);
    f.right = hvio::test::warpView(texture, hvio::test::affine(image, angle, tx - 12.0 * scale, ty),
                                   image);
    out.push_back(f);
  }
  return out;
}

void frontendStereoFrame(benchmark::State& state) {
  cv::setNumThreads(1);
  const cv::Size image(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const std::vector<StereoFrame> seq = makeSequence(image, 30);
  const hvio::Calibration calib = hvio::test::pinholeStereo(image, 0.625 * image.width, 0.1);
  hvio::frontend::FeatureTracker tracker(hvio::frontend::FrontendParams(), calib);
  int64_t t_ns = 0;
  size_t k = 0;
  bool forward = true;
  size_t features = 0;
  for (auto _ : state) {
    StereoFrame f = seq[k];
    t_ns += 50'000'000;
    f.t_ns = t_ns;
    features += tracker.process(f).features.size();
    if (k + 1 == seq.size()) forward = false;
    if (k == 0) forward = true;
    k = forward ? k + 1 : k - 1;
  }
  state.counters["features"] =
      benchmark::Counter(static_cast<double>(features), benchmark::Counter::kAvgIterations);
}

BENCHMARK(frontendStereoFrame)
    ->Args({640, 400})
    ->Args({1280, 800})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
