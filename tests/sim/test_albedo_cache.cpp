#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "sim/albedo_cache.h"
#include "sim/scene.h"

namespace hvio::sim {
namespace {

constexpr double kFilter = AlbedoCache::kTexelFilter;

std::unique_ptr<Scene> helipad() { return Scene::create(SceneType::kHelipad, {256}, 3); }

// At a texel centre and a footprint of exactly one texel of level L the lookup is that texel:
// the scene's albedo there. Centres on both sides of tile edges and of the origin (negative
// indices) check the tile arithmetic.
TEST(AlbedoCache, TexelCentresHoldTheScenesAlbedo) {
  const auto scene = helipad();
  const AlbedoCache cache(*scene, 64 << 20);
  AlbedoCache::Reader reader(cache);
  const int n = AlbedoCache::kTileTexels;
  for (const int level : {0, 3, 9, 15, AlbedoCache::kLevels - 1}) {
    const double texel_m = AlbedoCache::texelM(level);
    for (const int i : {-n - 1, -n, -1, 0, 1, n - 1, n, 5 * n + 7}) {
      for (const int j : {-2 * n, -1, 0, n - 1, n}) {
        const double x_m = (i + 0.5) * texel_m, y_m = (j + 0.5) * texel_m;
        // float texels: relative 1e-7 of an albedo below 1.
        EXPECT_NEAR(reader.albedo(x_m, y_m, texel_m), scene->albedo(x_m, y_m, kFilter * texel_m),
                    1e-6)
            << "level " << level << " texel " << i << ", " << j;
      }
    }
  }
}

// Between texel centres a lookup interpolates bilinearly, also across tile edges, and
// between levels linearly in log2 of the footprint; footprints beyond the pyramid's ends use
// its end levels.
TEST(AlbedoCache, InterpolatesWithinAndBetweenLevels) {
  const auto scene = helipad();
  const AlbedoCache cache(*scene, 64 << 20);
  AlbedoCache::Reader reader(cache);
  const int level = 5;
  const double texel_m = AlbedoCache::texelM(level);
  auto at = [&](int i, int j) {
    return scene->albedo((i + 0.5) * texel_m, (j + 0.5) * texel_m, kFilter * texel_m);
  };
  const int edge = AlbedoCache::kTileTexels - 1;  // the last texel of tile 0, beside tile 1
  for (const double a : {0.0, 0.25, 0.9}) {
    for (const double b : {0.1, 0.5}) {
      const double expected = (1 - a) * (1 - b) * at(edge, edge) +
                              a * (1 - b) * at(edge + 1, edge) + (1 - a) * b * at(edge, edge + 1) +
                              a * b * at(edge + 1, edge + 1);
      EXPECT_NEAR(reader.albedo((edge + 0.5 + a) * texel_m, (edge + 0.5 + b) * texel_m, texel_m),
                  expected, 1e-6);
    }
  }
  const double x_m = 3.3, y_m = -1.7;
  const double fine = reader.albedo(x_m, y_m, texel_m);
  const double coarse = reader.albedo(x_m, y_m, 2.0 * texel_m);
  EXPECT_NEAR(reader.albedo(x_m, y_m, std::sqrt(2.0) * texel_m), 0.5 * (fine + coarse), 1e-6);
  EXPECT_NEAR(reader.albedo(x_m, y_m, 1e-9), reader.albedo(x_m, y_m, AlbedoCache::texelM(0)), 1e-7);
  const double top_m = AlbedoCache::texelM(AlbedoCache::kLevels - 1);
  EXPECT_NEAR(reader.albedo(x_m, y_m, 1e6), reader.albedo(x_m, y_m, top_m), 1e-7);
}

// Four lookups at once return what four single lookups do, to the bit: groups within one tile
// (the lanes, also at negative coordinates and beside tile edges), across tile edges and level
// boundaries and beyond both ends of the pyramid (one by one).
TEST(AlbedoCache, FourLookupsAreTheSingleOnes) {
  const auto scene = helipad();
  const AlbedoCache cache(*scene, 64 << 20);
  AlbedoCache::Reader four_reader(cache), single_reader(cache);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int in_lanes = 0, groups = 0;
  for (const double log2_footprint :
       {-14.0, -12.0, -11.5, -7.0, -6.3, -6.0, 0.5, 10.9, 11.0, 12.0}) {
    for (int group = 0; group < 200; ++group) {
      // Neighbouring pixels: a start anywhere within +-40 m, steps of about a footprint.
      const double footprint = std::exp2(log2_footprint);
      double x[4], y[4], fp[4], albedo[4];
      const double x0 = 80.0 * (unit(rng) - 0.5), y0 = 80.0 * (unit(rng) - 0.5);
      for (int k = 0; k < 4; ++k) {
        x[k] = x0 + k * footprint * (0.5 + unit(rng));
        y[k] = y0 + k * footprint * (unit(rng) - 0.5);
        fp[k] = footprint * std::exp2(0.02 * (unit(rng) - 0.5));
      }
      in_lanes += four_reader.albedoFour(x, y, fp, albedo) ? 1 : 0;
      ++groups;
      for (int k = 0; k < 4; ++k) {
        EXPECT_EQ(albedo[k], single_reader.albedo(x[k], y[k], fp[k]))
            << "footprint 2^" << log2_footprint << " group " << group << " point " << k;
      }
    }
  }
  // Four of the ten footprints lie inside the pyramid away from a level boundary; their groups,
  // mostly within one tile, take the lanes (591 of the 2000 groups on an AVX2 CPU); none
  // without AVX2.
  if (cache.looksUpFourAtOnce()) {
    EXPECT_GT(in_lanes, groups / 4);
  } else {
    EXPECT_EQ(in_lanes, 0);
  }
}

// A cache much smaller than the ground looked up evicts tiles, stays within its size and
// returns the same values as one that keeps everything.
TEST(AlbedoCache, EvictionKeepsTheSizeAndTheValues) {
  const auto scene = helipad();
  const AlbedoCache small(*scene, 1 << 20), large(*scene, 256 << 20);
  AlbedoCache::Reader a(small), b(large);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> position_m(-30.0, 30.0), log2_footprint_m(-12.0, -2.0);
  size_t most = 0;
  for (int k = 0; k < 1500; ++k) {
    const double x_m = position_m(rng), y_m = position_m(rng);
    const double footprint_m = std::exp2(log2_footprint_m(rng));
    ASSERT_EQ(a.albedo(x_m, y_m, footprint_m), b.albedo(x_m, y_m, footprint_m)) << k;
    most = std::max(most, small.tileCount());
  }
  // 1 MiB holds 62 tiles of 65 x 65 floats.
  EXPECT_LE(most, 62u);
  EXPECT_GT(small.evictedTiles(), 0u);
  EXPECT_EQ(large.evictedTiles(), 0u);
  EXPECT_GT(large.tileCount(), 300u);
}

}  // namespace
}  // namespace hvio::sim
