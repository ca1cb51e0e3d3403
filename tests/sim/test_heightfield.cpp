#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "sim/heightfield.h"
#include "sim/scene.h"

namespace hvio::sim {
namespace {

// Rows of rays fanning out of one origin, as a camera's pixel rows do: directions up to 60 deg
// off the nadir in one plane, footprints growing along the row so that the level of detail
// changes within it, a few rays pointing up or along the ground.
std::vector<Vec3> fanOfRays(std::mt19937_64* rng, size_t n) {
  std::uniform_real_distribution<double> angle(-1.05, 1.05), tilt(-0.3, 0.3);
  const double azimuth = angle(*rng), across = tilt(*rng);
  std::vector<Vec3> d(n);
  for (size_t i = 0; i < n; ++i) {
    const double along = -1.05 + 2.1 * static_cast<double>(i) / static_cast<double>(n);
    d[i] = Vec3(std::sin(along) * std::cos(azimuth) - across * std::sin(azimuth),
                std::sin(along) * std::sin(azimuth) + across * std::cos(azimuth), -std::cos(along))
               .normalized();
  }
  d[n / 3] = Vec3(0.6, 0.0, 0.8);    // up
  d[n / 2] = Vec3(1.0, 0.0, -1e-7);  // along the ground: no hit within the march's bounds
  return d;
}

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(Heightfield, RowsOfRaysMeetTheGroundWhereEachRayDoes) {
  // The renderer casts a pixel row at once (four rays per AVX2 march where the CPU has it);
  // each range must be the single ray's to the bit, so that the images do not depend on it.
  SceneParams params;
  params.texture_size = 256;
  const auto lawn = Scene::create(SceneType::kLawn, params, 7);
  std::mt19937_64 rng(3);
  size_t hits = 0, misses = 0, compared = 0;
  for (const double height_m : {0.05, 0.15, 0.35, 1.0, 6.0, 30.0}) {
    for (int row = 0; row < 40; ++row) {
      const Vec3 o_w(std::uniform_real_distribution<double>(-50.0, 50.0)(rng),
                     std::uniform_real_distribution<double>(-50.0, 50.0)(rng), height_m);
      const size_t n = 641;  // not a multiple of four: the last ray goes alone
      const std::vector<Vec3> d_w = fanOfRays(&rng, n);
      std::vector<double> footprint_per_m(n), t(n, 0.0);
      for (size_t i = 0; i < n; ++i) footprint_per_m[i] = 1e-3 * (1.0 + 3.0 * i / n);
      if (row % 4 == 0) footprint_per_m.assign(n, 0.0);  // the finest level everywhere
      lawn->intersectAll(o_w, d_w.data(), footprint_per_m.data(), n, t.data());
      for (size_t i = 0; i < n; ++i) {
        double t_single = 0.0;
        const bool hit = lawn->intersect(o_w, d_w[i], footprint_per_m[i], &t_single);
        ++compared;
        if (!hit) {
          ++misses;
          EXPECT_LT(t[i], 0.0) << "ray " << i << " at " << height_m << " m";
          continue;
        }
        ++hits;
        EXPECT_TRUE(sameBits(t[i], t_single))
            << "ray " << i << " at " << height_m << " m: " << t[i] << " against " << t_single;
      }
    }
  }
  // Each row has its upward ray and the grazing one; the rest meet the lawn.
  EXPECT_EQ(misses, 2u * 6 * 40);
  EXPECT_EQ(hits + misses, compared);
  RecordProperty("four_ray_march", Heightfield::marchesFourRaysAtOnce() ? "avx2" : "none");
}

}  // namespace
}  // namespace hvio::sim
