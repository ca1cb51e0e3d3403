#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "reference_frames.h"
#include "sim/renderer.h"
#include "sim/scene.h"
#include "sim/simulate.h"
#include "sim/texture.h"
#include "sim_fixture.h"
#include "test_utils.h"

namespace hvio::sim {
namespace {

namespace fs = std::filesystem;

TEST(Texture, SpectralNoiseIsNormalisedAndPeriodic) {
  const cv::Mat1f n = spectralNoise(128, 4, 2.0, 32.0, 0.5);
  cv::Scalar mean, stddev;
  cv::meanStdDev(n, mean, stddev);
  EXPECT_NEAR(mean[0], 0.0, 1e-4);
  EXPECT_NEAR(stddev[0], 1.0, 1e-4);
  // Across the wrap-around the step is like any step between neighbours (no seam).
  double inside = 0.0, seam = 0.0;
  for (int r = 0; r < 128; ++r) {
    inside += std::abs(n(r, 64) - n(r, 63));
    seam += std::abs(n(r, 0) - n(r, 127));
  }
  EXPECT_LT(seam, 1.5 * inside);
  EXPECT_THROW(spectralNoise(100, 1, 2.0, 8.0, 0.0), std::invalid_argument);
}

TEST(Texture, MipSamplingAveragesOverTheFootprint) {
  cv::Mat1f img(64, 64);
  for (int r = 0; r < 64; ++r) {
    for (int c = 0; c < 64; ++c) img(r, c) = static_cast<float>((r + c) % 2);  // checkerboard
  }
  const MipTexture tex(img, 0.01, 0.0, Vec2::Zero());
  EXPECT_NEAR(tex.sample(0.035, 0.045, 0.001), img(4, 3), 1e-6);  // texel centre, magnified
  EXPECT_NEAR(tex.sample(0.035, 0.045, 0.04), 0.5, 1e-6);         // footprint of 4 texels
  EXPECT_NEAR(tex.sample(0.3, 0.2, 10.0), 0.5, 1e-6);             // beyond the top level
}

TEST(Texture, CoarserLevelIsTheFinestWhoseTexelCoversTheFootprint) {
  // 64 texels: levels 0-6. A texel of 0.004 m is not a power of two, so the boundaries are
  // where log2 rounds either way.
  const MipTexture tex(cv::Mat1f(64, 64, 0.0f), 0.004, 0.0, Vec2::Zero());
  EXPECT_EQ(tex.coarserLevel(0.0), 0);
  EXPECT_EQ(tex.coarserLevel(1e-9), 0);
  for (int level = 0; level <= 6; ++level) {
    const double texel_m = 0.004 * std::ldexp(1.0, level);
    EXPECT_EQ(tex.coarserLevel(texel_m), level) << level;
    EXPECT_EQ(tex.coarserLevel(std::nextafter(texel_m, 1.0)), std::min(level + 1, 6)) << level;
    EXPECT_EQ(tex.coarserLevel(0.75 * texel_m), level) << level;
  }
  EXPECT_EQ(tex.coarserLevel(1e9), 6);
  EXPECT_EQ(tex.coarserLevel(std::numeric_limits<double>::infinity()), 6);
}

// Albedo differences between neighbours 2.5 mm apart (both directions) on the 1 m x 1 m patch
// with corner p, with a 2.5 mm footprint (the resolution of a 640 px image 1 m above the
// ground, where the fine grain matters). Differences keep the fine and mid scales whose
// repetition would show and drop the coarse layer's trend across the patch, which two
// unrelated patches can share by chance.
std::vector<double> patchDetail(const Scene& scene, const Vec2& p) {
  constexpr int kN = 400;
  constexpr double kStepM = 1.0 / kN;
  cv::Mat1d albedo(kN + 1, kN + 1);
  for (int i = 0; i <= kN; ++i) {
    for (int j = 0; j <= kN; ++j)
      albedo(i, j) = scene.albedo(p.x() + i * kStepM, p.y() + j * kStepM, kStepM);
  }
  std::vector<double> detail;
  for (int i = 0; i < kN; ++i) {
    for (int j = 0; j < kN; ++j) {
      detail.push_back(albedo(i + 1, j) - albedo(i, j));
      detail.push_back(albedo(i, j + 1) - albedo(i, j));
    }
  }
  return detail;
}

double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = static_cast<double>(a.size());
  double sa = 0.0, sb = 0.0, saa = 0.0, sbb = 0.0, sab = 0.0;
  for (size_t k = 0; k < a.size(); ++k) {
    sa += a[k];
    sb += b[k];
    saa += a[k] * a[k];
    sbb += b[k] * b[k];
    sab += a[k] * b[k];
  }
  return (sab - sa * sb / n) / std::sqrt((saa - sa * sa / n) * (sbb - sb * sb / n));
}

TEST(Scene, TexturesDoNotRepeatWithinTheLargestFootprint) {
  // Periods of the single texture layers at the default texture size (2048 texels): fine
  // 0.5 mm (and 0.5 mm * 1.3247) at 1.13 (-0.21) rad, mid 1.6 cm (and * 1.3247) at -0.57
  // (0.93) rad. Each alone would repeat the albedo exactly after a period along its axes.
  struct Period {
    double period_m, rotation_rad;
    std::vector<int> multiples;
  };
  const double plastic = 1.324717957244746;
  const std::vector<Period> periods = {{0.0005 * 2048, 1.13, {1, 2, 4, 8, 16}},
                                       {0.0005 * plastic * 2048, -0.21, {1, 2, 4, 8, 12}},
                                       {0.016 * 2048, -0.57, {1, 2, 3}},
                                       {0.016 * plastic * 2048, 0.93, {1, 2}}};
  for (const SceneType type : {SceneType::kHelipad, SceneType::kAsphalt}) {
    const std::unique_ptr<Scene> scene = Scene::create(type, SceneParams{}, 1);
    // Off the apron, markings and targets; every shift below keeps x >= 30 m.
    const Vec2 p(30.0, 30.0);
    const std::vector<double> reference = patchDetail(*scene, p);
    // The measure sees the texture: a fifth of a sample step away (0.5 mm) the detail is
    // still mostly the same (0.68-0.79 at 1 mm).
    EXPECT_GT(correlation(reference, patchDetail(*scene, p + Vec2(0.0005, 0.0))), 0.5);
    for (const Period& period : periods) {
      const double c = std::cos(period.rotation_rad), s = std::sin(period.rotation_rad);
      for (const Vec2& axis : {Vec2(c, s), Vec2(-s, c)}) {
        const Vec2 forward = axis.x() >= 0.0 ? axis : Vec2(-axis);
        for (const int k : period.multiples) {
          const Vec2 shift = k * period.period_m * forward;
          // 160000 samples of a texture with ~1 cm correlation length: about 1e4 independent
          // ones, so unrelated patches correlate within +-0.01 (1 sigma); the single fine
          // layer before the mix correlated 0.84 (helipad) and 0.95 (asphalt) at its period.
          EXPECT_LT(std::abs(correlation(reference, patchDetail(*scene, p + shift))), 0.1)
              << static_cast<int>(type) << " shift " << shift.transpose();
        }
      }
    }
  }
}

struct RenderSetup {
  SimParams params;
  Calibration calib;
  std::unique_ptr<Scene> scene;
  RenderSetup() {
    params.scene_params.texture_size = 512;
    calib = makeCalibration(params);
    scene = makeScene(params);
  }
};

// Finds the saddle corner at the centre of a ground target near its true projection.
TEST(Renderer, GroundTargetCornerLandsOnItsProjection) {
  const RenderSetup setup;
  const Illumination illumination(setup.params.illumination, 1);
  const CameraModel& model = setup.calib.cam0.model;
  const CameraRenderer renderer(model, setup.params.render, 1.0);
  const GroundTarget& target = setup.scene->targets().front();
  const Vec3 p_w(target.center_w_m.x(), target.center_w_m.y(), 0.0);
  struct Case {
    Vec3 offset_w;  // camera from the target
    Vec3 rpy;       // camera tilt
  };
  // Centre, a tilted view and a corner of the image (strongest distortion).
  for (const Case& c : {Case{Vec3(0.01, 0.02, 1.5), Vec3(0, 0, 0.3)},
                        Case{Vec3(0.4, -0.3, 2.0), Vec3(0.2, -0.15, 1.0)},
                        Case{Vec3(-1.2, 0.7, 2.0), Vec3(0.05, 0.05, -0.4)}}) {
    const Quat q_w_c(Eigen::AngleAxisd(c.rpy.z(), Vec3::UnitZ()) *
                     Eigen::AngleAxisd(M_PI + c.rpy.y(), Vec3::UnitX()) *
                     Eigen::AngleAxisd(c.rpy.x(), Vec3::UnitY()));
    const SE3 T_w_c(q_w_c, p_w + c.offset_w);
    Vec2 uv;
    ASSERT_TRUE(model.project(T_w_c.inverse() * p_w, &uv));
    ASSERT_TRUE(model.isInImage(uv, 20.0));
    // The reference renderer's per-sample albedo and the default albedo cache.
    const AlbedoCache cache(*setup.scene, 64 << 20);
    for (const AlbedoCache* albedo_cache : {static_cast<const AlbedoCache*>(nullptr), &cache}) {
      const cv::Mat1b image =
          renderer.render(*setup.scene, albedo_cache, illumination, {T_w_c}, 0.0, 7);
      // Start 2 px off so the refinement has to find the corner in the image.
      std::vector<cv::Point2f> corner = {
          cv::Point2f(static_cast<float>(uv.x() + 1.5), static_cast<float>(uv.y() - 1.5))};
      cv::cornerSubPix(image, corner, cv::Size(5, 5), cv::Size(-1, -1),
                       cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-4));
      // The bound: 0.5 px.
      EXPECT_LT(std::hypot(corner[0].x - uv.x(), corner[0].y - uv.y()), 0.5)
          << "projection " << uv.transpose() << " found " << corner[0] << " cached "
          << (albedo_cache != nullptr);
    }
  }
}

TEST(Renderer, RestingRigSeesLittleStereoOverlapAndBlur) {
  // Cameras 10 cm above the ground with a 0.1 m baseline: the pair overlaps in well under
  // two thirds of the image, and defocus removes the fine detail seen from higher up.
  const RenderSetup setup;
  const CameraModel& model = setup.calib.cam0.model;
  const SE3 T_w_b(Quat::Identity(), Vec3(0, 0, 0.18));
  const SE3 T_w_c0 = T_w_b * setup.calib.cam0.T_b_c, T_w_c1 = T_w_b * setup.calib.cam1.T_b_c;
  int seen = 0, total = 0;
  for (int v = 0; v < model.height(); v += 10) {
    for (int u = 0; u < model.width(); u += 10) {
      const Vec3 d = T_w_c0.quat() * model.unproject(Vec2(u, v)).normalized();
      double t = 0.0;
      ASSERT_TRUE(setup.scene->intersect(T_w_c0.translation(), d, 0.0, &t));
      Vec2 uv1;
      ++total;
      if (setup.calib.cam1.model.project(T_w_c1.inverse() * (T_w_c0.translation() + t * d), &uv1) &&
          setup.calib.cam1.model.isInImage(uv1)) {
        ++seen;
      }
    }
  }
  EXPECT_LT(static_cast<double>(seen) / total, 0.65);
  EXPECT_GT(seen, 0);
}

TEST(Renderer, DefocusBlursTheGroundCloseToTheLens) {
  // At rest the ground is 10 cm from a lens focused at 8 m: about 4 px of defocus, which
  // must remove most of the image's fine detail compared with a pinhole (aperture 0): the
  // finest grain has 1 mm (4 px) wavelength, which a 4 px blur circle nearly erases.
  RenderSetup setup;
  setup.params.scene = SceneType::kAsphalt;  // grain everywhere, no paint
  setup.scene = makeScene(setup.params);
  setup.params.render.read_noise_dn = 0.0;
  setup.params.render.shot_noise_dn = 0.0;
  CameraRenderParams pinhole = setup.params.render;
  pinhole.aperture_mm = 0.0;
  const Illumination illumination(setup.params.illumination, 1);
  const SE3 T_w_c = SE3(Quat::Identity(), Vec3(0, 0, 0.18)) * setup.calib.cam0.T_b_c;
  auto detail = [&](const CameraRenderParams& params) {
    const CameraRenderer renderer(setup.calib.cam0.model, params, 1.0);
    cv::Mat laplacian;
    cv::Laplacian(renderer.render(*setup.scene, nullptr, illumination, {T_w_c}, 0.0, 1), laplacian,
                  CV_32F);
    return cv::norm(laplacian, cv::NORM_L1);
  };
  EXPECT_LT(detail(setup.params.render), 0.5 * detail(pinhole));
}

// The speed-ups (inlined texture sampling, the lawn's bounded ray march) must not change what
// is drawn: a 1-ulp change of an albedo may move a pixel across a rounding boundary, nothing
// more. Bound: under 0.01 gray levels on average (10 times more pixels than chance rounding
// flips would give), no pixel off by more than 1.
void expectSameImage(const cv::Mat1b& image, const cv::Mat1b& stored, const std::string& name) {
  ASSERT_EQ(image.size(), stored.size()) << name;
  cv::Mat difference;
  cv::absdiff(image, stored, difference);
  EXPECT_LT(cv::mean(difference)[0], 0.01) << name;
  double max_difference = 0.0;
  cv::minMaxLoc(difference, nullptr, &max_difference);
  EXPECT_LE(max_difference, 1.0) << name;
}

TEST(Renderer, DrawsTheReferenceFramesOfTheUnoptimisedRenderer) {
  for (const test::ReferenceFrame& frame : test::referenceFrames()) {
    const cv::Mat1b reference =
        cv::imread("tests/sim/data/reference_" + frame.name + ".png", cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(reference.empty()) << frame.name;
    expectSameImage(test::renderReferenceFrame(frame), reference, frame.name);
  }
}

// What `hvio simulate` draws by default must not change unnoticed either: the reference frames
// through the albedo cache against tests/sim/data/cached_<name>.png (drawn by the renderer of
// 5a89c26; the exact_ lawn frames by that of the change that made the exact intersection the
// default), with the same bound. For an intended change of the default images, run it once
// with HVIO_UPDATE_GOLDEN=1 in the environment: it writes the files (and fails); look at them
// and commit them.
TEST(Renderer, DrawsTheCachedFramesAsBefore) {
  const bool update = std::getenv("HVIO_UPDATE_GOLDEN") != nullptr;
  for (const test::ReferenceFrame& frame : test::defaultRendererFrames()) {
    const std::string path = "tests/sim/data/cached_" + frame.name + ".png";
    const cv::Mat1b image = test::renderReferenceFrame(frame, true);
    if (update) {
      ASSERT_TRUE(cv::imwrite(path, image)) << path;
      ADD_FAILURE() << path << " written (HVIO_UPDATE_GOLDEN): look at it and commit it";
      continue;
    }
    const cv::Mat1b stored = cv::imread(path, cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(stored.empty()) << path << " is missing (HVIO_UPDATE_GOLDEN=1 writes it)";
    expectSameImage(image, stored, frame.name);
  }
}

// The passes in AVX2 lanes do the scalar arithmetic: the same bytes, with and without the cache
// (the frames hold blur poses, noise, defocus and both lawn intersections; one 322 pixels wide
// ends its rows with two pixels outside the lanes).
TEST(Renderer, FourPixelLanesDrawTheSameBytes) {
  const bool lanes =
      sim::CameraRenderer(CameraModel(), sim::CameraRenderParams(), 1.0).rendersFourPixelsAtOnce();
  if (!lanes) GTEST_SKIP() << "no AVX2 on this CPU: the scalar passes are the only ones";
  std::vector<test::ReferenceFrame> frames = test::defaultRendererFrames();
  frames.push_back(frames.back());
  frames.back().name += "_322";
  frames.back().width_px = 322;
  for (const test::ReferenceFrame& frame : frames) {
    for (const bool cached : {false, true}) {
      const cv::Mat1b four = test::renderReferenceFrame(frame, cached, true);
      const cv::Mat1b one = test::renderReferenceFrame(frame, cached, false);
      EXPECT_EQ(cv::countNonZero(four != one), 0) << frame.name << (cached ? " cached" : "");
    }
  }
}

double meanAbsLaplacian(const cv::Mat1b& image) {
  cv::Mat laplacian;
  cv::Laplacian(image, laplacian, CV_32F);
  return cv::mean(cv::abs(laplacian))[0];
}

// The albedo cache draws what the per-sample albedo draws, up to the filtering. Measured on the
// reference frames: mean within 0.18 gray levels; mean |difference| 0.07-0.29 standard
// deviations of the image (largest at rest on the lawn, where the finest texels are half the
// grain); mean |Laplacian| 83-102 % of the per-sample albedo's.
TEST(Renderer, AlbedoCacheDrawsTheSameGround) {
  for (const test::ReferenceFrame& frame : test::referenceFrames()) {
    const cv::Mat1b exact = test::renderReferenceFrame(frame);
    const cv::Mat1b cached = test::renderReferenceFrame(frame, true);
    cv::Scalar mean, stddev;
    cv::meanStdDev(exact, mean, stddev);
    // The brightness: both average the same albedo; half a gray level is where a bias would
    // start to show in the 8-bit images.
    EXPECT_NEAR(cv::mean(cached)[0], mean[0], 0.5) << frame.name;
    // The content: two unrelated images of these statistics differ by 2 / sqrt(pi) = 1.13
    // standard deviations on average; under a third of that is the same ground.
    cv::Mat difference;
    cv::absdiff(exact, cached, difference);
    EXPECT_LT(cv::mean(difference)[0], 0.35 * stddev[0]) << frame.name;
    // The detail: with a filter of one texel the cache kept 65-73 % of it on the lawn take-off
    // (too blurred); more than per-sample albedo's would be aliasing.
    const double detail = meanAbsLaplacian(cached) / meanAbsLaplacian(exact);
    EXPECT_GT(detail, 0.75) << frame.name;
    EXPECT_LT(detail, 1.1) << frame.name;
  }
}

// Runs the simulator for a short sequence and returns the dataset folder.
void simulateShort(const std::string& dir, const std::vector<std::string>& extra) {
  std::vector<std::string> overrides = test::smallSimOverrides();
  overrides.push_back("duration_s=0.6");
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  simulate(sim::loadScenario("configs/sim/oblique_takeoff.yaml", overrides), dir);
}

std::map<std::string, std::string> readTree(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file()) {
      files[fs::relative(entry.path(), dir).string()] = test::readText(entry.path().string());
    }
  }
  return files;
}

TEST(Simulate, SameSeedWritesIdenticalFilesAndAnotherSeedDoesNot) {
  test::TempDir dir;
  simulateShort(dir / "a", {"seed=5", "duration_s=3.3"});
  simulateShort(dir / "b", {"seed=5", "duration_s=3.3"});
  simulateShort(dir / "c", {"seed=6", "duration_s=3.3"});
  const auto a = readTree(dir / "a"), b = readTree(dir / "b"), c = readTree(dir / "c");
  // 67 frames per camera, 5 csv, 4 sensor.yaml, simulation.yaml, marker
  EXPECT_EQ(a.size(), 2u * 67u + 11u);
  EXPECT_EQ(a.at("simulation.yaml"),
            "# written by hvio simulate (keys: lib/sim/README.md)\n"
            "scene: helipad\nseed: 5\nduration_s: 3.3\ncamera: {width: 80, height: 50}\n"
            "scene_texture: {size: 256}\n"
            "# reference (the default): the scene's albedo at every sample; albedo_cache: faster\n"
            "renderer: reference\n");
  EXPECT_TRUE(a == b);
  const std::string last = "mav0/cam0/data/" + std::to_string(1600000003300000000ll) + ".png";
  ASSERT_TRUE(a.count(last) && c.count(last));
  EXPECT_NE(a.at(last), c.at(last));
  EXPECT_NE(a.at("mav0/imu0/data.csv"), c.at("mav0/imu0/data.csv"));
}

// The default reference renderer (the albedo cache's case is the next test).
TEST(Simulate, ThreadCountDoesNotChangeTheOutput) {
  test::TempDir dir;
  const std::vector<std::string> reference = {"seed=2", "duration_s=0.2"};
  simulateShort(dir / "one", reference);
  std::vector<std::string> three = reference;
  three.push_back("render.threads=3");
  simulateShort(dir / "three", three);
  EXPECT_TRUE(readTree(dir / "one") == readTree(dir / "three"));
}

// The albedo cache's tiles are computed by whichever thread needs them first, and evicted when
// the cache is full (1 MB holds 59 tiles; the unit test shows that eviction happens and keeps
// the values); neither may change a pixel.
TEST(Simulate, AlbedoCacheOutputDoesNotDependOnThreadsOrEviction) {
  test::TempDir dir;
  const std::vector<std::string> full_size = {"camera.width=640", "camera.height=400",
                                              "duration_s=0.1", "seed=2"};
  auto run = [&](const std::string& name, std::vector<std::string> extra) {
    extra.insert(extra.end(), full_size.begin(), full_size.end());
    simulateShort(dir / name, extra);
    return readTree(dir / name);
  };
  auto cached = run("cached", {"render.albedo_cache_mb=256"});
  EXPECT_TRUE(cached == run("threads", {"render.albedo_cache_mb=256", "render.threads=3"}));
  EXPECT_TRUE(cached == run("small", {"render.albedo_cache_mb=1"}));
  auto exact = run("exact", {"render.albedo_cache_mb=0"});
  // The dataset says which renderer drew it; the images differ too.
  EXPECT_NE(cached["simulation.yaml"].find("\nrenderer: albedo_cache\n"), std::string::npos);
  EXPECT_NE(exact["simulation.yaml"].find("\nrenderer: reference\n"), std::string::npos);
  cached.erase("simulation.yaml");
  exact.erase("simulation.yaml");
  EXPECT_FALSE(cached == exact);
}

TEST(Simulate, EveryScenePlaneAndLawnRenders) {
  for (const char* scene : {"asphalt", "lawn"}) {
    test::TempDir dir;
    simulateShort(dir / "ds", {std::string("scene=") + scene, "duration_s=0.1"});
    EXPECT_TRUE(fs::exists(dir / "ds/mav0/cam1/data/1600000000100000000.png")) << scene;
  }
}

// The lawn's exact intersection draws other images than its march, and the dataset says which
// drew it.
TEST(Simulate, LawnIntersectionIsRecordedAndChangesTheImages) {
  test::TempDir dir;
  auto run = [&](const std::string& intersection) {
    simulateShort(dir / intersection,
                  {"scene=lawn", "duration_s=0.1", "lawn.intersection=" + intersection});
    return readTree(dir / intersection);
  };
  auto march = run("march"), exact = run("exact");
  EXPECT_NE(march["simulation.yaml"].find("\nlawn: {intersection: march}\n"), std::string::npos);
  EXPECT_NE(exact["simulation.yaml"].find("\nlawn: {intersection: exact}\n"), std::string::npos);
  const std::string image = "mav0/cam0/data/1600000000000000000.png";
  ASSERT_TRUE(march.count(image) && exact.count(image));
  EXPECT_NE(march[image], exact[image]);
  EXPECT_EQ(march["mav0/imu0/data.csv"], exact["mav0/imu0/data.csv"]);
}

}  // namespace
}  // namespace hvio::sim
