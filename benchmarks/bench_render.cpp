// Rendering speed of the simulator: one 640x400 stereo pair (both images) per iteration, and
// PNG encoding of one image at the writer's settings. frames_per_s counts stereo pairs.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "sim/heightfield.h"
#include "sim/simulate.h"

namespace {

using hvio::SE3;
using hvio::Vec3;
using namespace hvio::sim;

struct Setup {
  SimParams params;
  hvio::Calibration calib;
  std::unique_ptr<Scene> scene;
  explicit Setup(SceneType type, ReliefIntersection lawn = SceneParams().lawn_intersection) {
    params.scene = type;
    params.scene_params.lawn_intersection = lawn;
    calib = makeCalibration(params);
    scene = makeScene(params);
  }
};

// cached: through an AlbedoCache shared by both cameras and kept across iterations, as
// hvio simulate renders; the rig moves 5 cm per iteration, so the cache also fills.
// four_lanes: the renderer's passes take four pixels at a time where the CPU can (the
// default); the heightfield casts its rays four at a time either way.
void renderPair(benchmark::State& state, SceneType type, double height_m, double speed_mps,
                bool cached = false, bool four_lanes = true) {
  const Setup setup(type);
  const AlbedoCache cache(*setup.scene, 256 << 20);
  const Illumination illumination(setup.params.illumination, 1);
  CameraRenderer left(setup.calib.cam0.model, setup.params.render, 1.0);
  CameraRenderer right(setup.calib.cam1.model, setup.params.render, 0.96);
  left.setRendersFourPixelsAtOnce(four_lanes);
  right.setRendersFourPixelsAtOnce(four_lanes);
  const double exposure_s = setup.params.render.exposure_ms * 1e-3;
  auto render_pair = [&](int frame) {
    for (const auto* cam : {&left, &right}) {
      const SE3& T_b_c = cam == &left ? setup.calib.cam0.T_b_c : setup.calib.cam1.T_b_c;
      const Vec3 p_begin(0.05 * frame, 0.0, height_m);
      const SE3 begin = SE3(hvio::Quat::Identity(), p_begin) * T_b_c;
      const SE3 end =
          SE3(hvio::Quat::Identity(), p_begin + Vec3(speed_mps * exposure_s, 0, 0)) * T_b_c;
      const int n = cam->blurSamples(*setup.scene, begin, end);
      std::vector<SE3> poses;
      for (int j = 0; j < n; ++j) {
        const double a = (j + 0.5) / n;
        poses.push_back(SE3(begin.quat(), (1 - a) * begin.translation() + a * end.translation()));
      }
      benchmark::DoNotOptimize(cam->render(*setup.scene, cached ? &cache : nullptr, illumination,
                                           poses, 0.05 * frame, frame));
    }
  };
  // The first pair fills the cache with the tiles in view; drawn before the timed loop, so that
  // the figure is the steady state (each iteration's 5 cm bring a strip of new tiles).
  if (cached) render_pair(-1);
  int frame = 0;
  for (auto _ : state) {
    render_pair(frame);
    ++frame;
  }
  state.counters["frames_per_s"] = benchmark::Counter(frame, benchmark::Counter::kIsRate);
}

void renderHelipadHover5m(benchmark::State& state) {
  renderPair(state, SceneType::kHelipad, 5.0, 0.0);
}
void renderHelipadFlight10m(benchmark::State& state) {
  renderPair(state, SceneType::kHelipad, 10.0, 8.0);
}
void renderHelipadRest(benchmark::State& state) {
  renderPair(state, SceneType::kHelipad, 0.18, 0.0);
}
void renderAsphaltFlight10m(benchmark::State& state) {
  renderPair(state, SceneType::kAsphalt, 10.0, 8.0);
}
void renderLawnHover5m(benchmark::State& state) { renderPair(state, SceneType::kLawn, 5.0, 0.0); }
void renderHelipadHover5mCached(benchmark::State& state) {
  renderPair(state, SceneType::kHelipad, 5.0, 0.0, true);
}
void renderAsphaltFlight10mCached(benchmark::State& state) {
  renderPair(state, SceneType::kAsphalt, 10.0, 8.0, true);
}
void renderLawnRestCached(benchmark::State& state) {
  renderPair(state, SceneType::kLawn, 0.18, 0.0, true);
}
void renderLawnHover5mCached(benchmark::State& state) {
  renderPair(state, SceneType::kLawn, 5.0, 0.0, true);
}
// The same with the renderer's passes one pixel at a time: the ratio of the lanes in one run.
void renderLawnHover5mCachedOnePixel(benchmark::State& state) {
  renderPair(state, SceneType::kLawn, 5.0, 0.0, true, false);
}

// The lawn's intersection alone (about a third of a lawn frame): every pixel ray of cam0
// hovering at 6 m, where the 60 s vertical take-off spends most of its time. by_row: the rays
// of each image row in one Scene::intersectAll, as the renderer casts them (four at a time in
// AVX2 lanes); else one Scene::intersect per ray. `lawn`: the march or the exact intersection.
void lawnIntersect(benchmark::State& state, bool by_row, ReliefIntersection lawn) {
  const Setup setup(SceneType::kLawn, lawn);
  const hvio::CameraModel& model = setup.calib.cam0.model;
  std::vector<Vec3> d_c;
  for (int v = 0; v < model.height(); ++v) {
    for (int u = 0; u < model.width(); ++u) {
      d_c.push_back(model.unproject(hvio::Vec2(u, v)).normalized());
    }
  }
  const size_t w = static_cast<size_t>(model.width());
  const std::vector<double> pixel_angle(
      d_c.size(), 2.0 * std::atan(0.5 * model.width() / model.fu()) / model.width());
  std::vector<Vec3> d_w(d_c.size());
  std::vector<double> t(d_c.size());
  int frame = 0;
  for (auto _ : state) {
    const SE3 T_w_c =
        SE3(hvio::Quat::Identity(), Vec3(0.05 * frame++, 0.0, 6.0)) * setup.calib.cam0.T_b_c;
    for (size_t i = 0; i < d_c.size(); ++i) d_w[i] = T_w_c.quat() * d_c[i];
    for (size_t i = 0; i < d_c.size(); i += w) {
      if (by_row) {
        setup.scene->intersectAll(T_w_c.translation(), &d_w[i], &pixel_angle[i], w, &t[i]);
      } else {
        for (size_t k = i; k < i + w; ++k) {
          setup.scene->intersect(T_w_c.translation(), d_w[k], pixel_angle[k], &t[k]);
        }
      }
    }
    benchmark::DoNotOptimize(t.data());
  }
  state.counters["rays_per_s"] =
      benchmark::Counter(static_cast<double>(frame) * d_c.size(), benchmark::Counter::kIsRate);
}
void lawnIntersectHover6m(benchmark::State& state) {
  lawnIntersect(state, false, ReliefIntersection::kMarch);
}
void lawnIntersectRowsHover6m(benchmark::State& state) {
  lawnIntersect(state, true, ReliefIntersection::kMarch);
}
void lawnIntersectExactHover6m(benchmark::State& state) {
  lawnIntersect(state, false, ReliefIntersection::kExact);
}
void lawnIntersectExactRowsHover6m(benchmark::State& state) {
  lawnIntersect(state, true, ReliefIntersection::kExact);
}

// How far the lawn's march (steps of one to two texels; range(1) = 0) or its exact intersection
// (range(1) = 1) lands from the first crossing of the heightfield it samples, on the lawn's
// relief (seed 1): every 4th pixel ray of cam0 hovering at range(0) cm, against a march in
// 0.1 mm steps refined by bisection on the same mip level (which itself steps over crossings
// thinner than 0.1 mm). Counters: the fraction of rays more than 1 cm off and the 90th and
// 99th percentiles, in metres; behind_1cm, the fraction more than 1 cm behind the reference
// (what stepping over a blade does; the rest are crossings the reference steps over).
void lawnIntersectionMisses(benchmark::State& state) {
  const Setup setup(SceneType::kLawn);
  const double height_m = 0.01 * static_cast<double>(state.range(0));
  const MipTexture texture = lawnRelief(2048, 1);
  const Heightfield field(
      texture, kLawnMaxHeightM,
      state.range(1) == 1 ? ReliefIntersection::kExact : ReliefIntersection::kMarch);
  const hvio::CameraModel& model = setup.calib.cam0.model;
  const double pixel_angle = 2.0 * std::atan(0.5 * model.width() / model.fu()) / model.width();
  const SE3 T_w_c = SE3(hvio::Quat::Identity(), Vec3(0.3, 0.2, height_m)) * setup.calib.cam0.T_b_c;
  const Vec3& o = T_w_c.translation();
  std::vector<double> error_m;
  size_t behind_1cm = 0;
  for (auto _ : state) {
    error_m.clear();
    behind_1cm = 0;
    for (int v = 0; v < model.height(); v += 4) {
      for (int u = 0; u < model.width(); u += 4) {
        const Vec3 d = T_w_c.quat() * model.unproject(hvio::Vec2(u, v)).normalized();
        double t = 0.0;
        Heightfield::March march{};
        if (!field.intersect(o, d, pixel_angle, &t)) continue;
        field.plan(o, d, pixel_angle, &march);
        const auto gap = [&](double tt) {
          return o.z() + tt * d.z() -
                 texture.sampleLevel(march.level, o.x() + tt * d.x(), o.y() + tt * d.y());
        };
        double hi = march.t_top;
        while (gap(hi) > 0.0 && hi < march.t_bottom) hi += 1e-4;
        double lo = std::max(march.t_top, hi - 1e-4);
        for (int k = 0; k < 40 && gap(lo) > 0.0; ++k) {
          const double mid = 0.5 * (lo + hi);
          (gap(mid) > 0.0 ? lo : hi) = mid;
        }
        const double behind_m = t - std::min(hi, march.t_bottom);
        behind_1cm += behind_m > 0.01;
        error_m.push_back(std::abs(behind_m));
      }
    }
  }
  std::sort(error_m.begin(), error_m.end());
  const size_t n = error_m.size();
  const auto over_1cm =
      std::count_if(error_m.begin(), error_m.end(), [](double e) { return e > 0.01; });
  state.counters["over_1cm"] = static_cast<double>(over_1cm) / static_cast<double>(n);
  state.counters["behind_1cm"] = static_cast<double>(behind_1cm) / static_cast<double>(n);
  state.counters["p90_m"] = error_m[n * 9 / 10];
  state.counters["p99_m"] = error_m[n * 99 / 100];
}

void pngEncode(benchmark::State& state) {
  const Setup setup(SceneType::kHelipad);
  const Illumination illumination(setup.params.illumination, 1);
  const CameraRenderer left(setup.calib.cam0.model, setup.params.render, 1.0);
  const cv::Mat1b image =
      left.render(*setup.scene, nullptr, illumination,
                  {SE3(hvio::Quat::Identity(), Vec3(0, 0, 5)) * setup.calib.cam0.T_b_c}, 0.0, 1);
  std::vector<uint8_t> buffer;
  for (auto _ : state) {
    cv::imencode(".png", image, buffer);
    benchmark::DoNotOptimize(buffer.data());
  }
}

BENCHMARK(renderHelipadHover5m)->Unit(benchmark::kMillisecond);
BENCHMARK(renderHelipadFlight10m)->Unit(benchmark::kMillisecond);
BENCHMARK(renderHelipadRest)->Unit(benchmark::kMillisecond);
BENCHMARK(renderAsphaltFlight10m)->Unit(benchmark::kMillisecond);
BENCHMARK(renderLawnHover5m)->Unit(benchmark::kMillisecond);
BENCHMARK(renderHelipadHover5mCached)->Unit(benchmark::kMillisecond);
BENCHMARK(renderAsphaltFlight10mCached)->Unit(benchmark::kMillisecond);
BENCHMARK(renderLawnRestCached)->Unit(benchmark::kMillisecond);
BENCHMARK(renderLawnHover5mCached)->Unit(benchmark::kMillisecond);
BENCHMARK(renderLawnHover5mCachedOnePixel)->Unit(benchmark::kMillisecond);
BENCHMARK(lawnIntersectHover6m)->Unit(benchmark::kMillisecond);
BENCHMARK(lawnIntersectRowsHover6m)->Unit(benchmark::kMillisecond);
BENCHMARK(lawnIntersectExactHover6m)->Unit(benchmark::kMillisecond);
BENCHMARK(lawnIntersectExactRowsHover6m)->Unit(benchmark::kMillisecond);
BENCHMARK(lawnIntersectionMisses)
    ->ArgsProduct({{35, 100, 200, 600}, {0, 1}})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(pngEncode)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
