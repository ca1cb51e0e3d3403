#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "sim/heightfield.h"
#include "sim/scene.h"

namespace hvio::sim {
namespace {

constexpr double kMaxHeightM = kLawnMaxHeightM;

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// A row of rays fanning out of one origin, as a camera's pixel row does: directions up to
// 60 deg off the nadir, plus one pointing up and one along the ground (both rejected).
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
  d[n / 3] = Vec3(0.6, 0.0, 0.8);
  d[n / 2] = Vec3(1.0, 0.0, -1e-7);
  return d;
}

// fanOfRays with three rays whose ground tracks run along the texel grid of `heights`, where
// the cell walk never crosses a column, a row or either (their track's cell-coordinate
// component is exactly 0): the nadir and, not normalised, one along each texture axis.
std::vector<Vec3> fanWithGridRays(std::mt19937_64* rng, size_t n, const MipTexture& heights) {
  std::vector<Vec3> d = fanOfRays(rng, n);
  const double c = heights.placement().cos, s = heights.placement().sin;
  d[n / 4] = Vec3(0.0, 0.0, -1.0);
  d[2 * n / 3] = Vec3(-s, c, -1.0);
  d[3 * n / 4] = Vec3(c, s, -1.0);
  return d;
}

// The lawn's grass relief, and a pattern of 0.16 m squares 0.2, 0 and 0.05 m high: rays
// above the high squares hit the slab's top, rays over the bare ground reach z = 0 without a
// bracket, and a group of four rays can mix both with ordinary hits.
std::vector<MipTexture> reliefs() {
  cv::Mat1f squares(256, 256);
  const float kSquareHeightsM[3] = {static_cast<float>(kMaxHeightM), 0.0f, 0.05f};
  for (int r = 0; r < squares.rows; ++r) {
    for (int c = 0; c < squares.cols; ++c) squares(r, c) = kSquareHeightsM[(r / 16 + c / 16) % 3];
  }
  return {lawnRelief(256, 1), MipTexture(squares, 0.01, 0.3, Vec2(0.2, 0.7))};
}

TEST(Heightfield, RowsOfRaysMeetTheGroundWhereEachRayDoes) {
  // The renderer casts a pixel row at once, four rays in AVX2 lanes (marched or walked cell by
  // cell); each range must be the single ray's to the bit, so that the images do not depend on
  // the CPU.
  std::mt19937_64 rng(3);
  const std::vector<MipTexture> all_reliefs = reliefs();
  for (const ReliefIntersection mode : {ReliefIntersection::kMarch, ReliefIntersection::kExact}) {
    SCOPED_TRACE(mode == ReliefIntersection::kExact ? "exact" : "march");
    for (const MipTexture& heights : all_reliefs) {
      const Heightfield field(heights, kMaxHeightM, mode);
      if (!field.castsFourRaysAtOnce()) GTEST_SKIP() << "no AVX2: rows are cast ray by ray";
      size_t rays = 0, in_fours = 0, misses = 0, mixed_groups = 0, at_bottom = 0;
      // Origins near the world's origin and 3e7 m away, where texel indices pass 2^31.
      for (const double offset_m : {0.0, 3e7}) {
        for (const double height_m : {0.05, 0.15, 0.35, 1.0, 6.0, 30.0}) {
          for (int row = 0; row < 20; ++row) {
            std::uniform_real_distribution<double> xy(-50.0, 50.0);
            const Vec3 o_w(offset_m + xy(rng), xy(rng), height_m);
            const size_t n = 641;  // not a multiple of four: the last ray goes alone
            const std::vector<Vec3> d_w = fanWithGridRays(&rng, n, heights);
            // Footprints growing along the row, so that the level changes within it; every
            // fourth row at the finest level.
            std::vector<double> footprint_per_m(n), t(n, 0.0);
            for (size_t i = 0; i < n; ++i) {
              footprint_per_m[i] = row % 4 == 0 ? 0.0 : 1e-3 * (1.0 + 3.0 * i / n);
            }
            in_fours += field.intersectAll(o_w, d_w.data(), footprint_per_m.data(), n, t.data());
            rays += n;
            // The march's special cases: a range that is its plan's t_top or t_bottom.
            std::vector<Heightfield::March> marches(n);
            std::vector<bool> planned(n);
            for (size_t i = 0; i < n; ++i) {
              planned[i] = field.plan(o_w, d_w[i], footprint_per_m[i], &marches[i]);
              at_bottom += planned[i] && t[i] == marches[i].t_bottom;
            }
            for (size_t g = 0; g + 4 <= n; g += 4) {
              int top = 0;
              for (size_t i = g; i < g + 4; ++i) top += planned[i] && t[i] == marches[i].t_top;
              mixed_groups += top > 0 && top < 4;
            }
            for (size_t i = 0; i < n; ++i) {
              double t_single = 0.0;
              if (!field.intersect(o_w, d_w[i], footprint_per_m[i], &t_single)) {
                ++misses;
                EXPECT_LT(t[i], 0.0) << "ray " << i << " at " << height_m << " m";
                continue;
              }
              EXPECT_TRUE(sameBits(t[i], t_single))
                  << "ray " << i << " at " << height_m << " m: " << t[i] << " against " << t_single;
            }
          }
        }
      }
      EXPECT_EQ(misses, 2u * 2 * 6 * 20);  // the upward and the grazing ray of each row
      // All but the groups holding a rejected ray, a level change or the last ray.
      EXPECT_GT(in_fours, rays * 9 / 10);
      if (&heights != &all_reliefs.front()) {
        EXPECT_GT(mixed_groups, 100u);
        EXPECT_GT(at_bottom, 100u);
      }
    }
  }
}

TEST(Heightfield, ExactIntersectionIsTheFirstCrossing) {
  // Against the level's bilinear surface sampled every 50 um along each ray: the exact range
  // is on the surface and no sample before it is below it. The march, on the same rays, lands
  // more than 1 cm behind it on part of the lawn's rays: the blades it steps over.
  std::mt19937_64 rng(11);
  const std::vector<MipTexture> all_reliefs = reliefs();
  for (const MipTexture& heights : all_reliefs) {
    const bool lawn = &heights == &all_reliefs.front();
    const Heightfield exact(heights, kMaxHeightM, ReliefIntersection::kExact);
    const Heightfield marched(heights, kMaxHeightM, ReliefIntersection::kMarch);
    size_t rays = 0, on_surface = 0, at_top = 0, at_bottom = 0, march_behind = 0;
    // Origins near the world's origin and 3e7 m away, where texel indices pass 2^31.
    for (const double offset_m : {0.0, 3e7}) {
      for (const double height_m : {0.05, 0.35, 1.0, 6.0}) {
        for (int row = 0; row < 2; ++row) {
          std::uniform_real_distribution<double> xy(-50.0, 50.0);
          const Vec3 o_w(offset_m + xy(rng), xy(rng), height_m);
          const size_t n = 161;
          const std::vector<Vec3> d_w = fanWithGridRays(&rng, n, heights);
          const std::vector<double> footprint_per_m(n, row % 2 == 0 ? 0.0 : 2e-3);
          std::vector<double> t_row(n);
          exact.intersectAll(o_w, d_w.data(), footprint_per_m.data(), n, t_row.data());
          for (size_t i = 0; i < n; ++i) {
            Heightfield::March march{};
            double t = -1.0;
            if (!exact.intersect(o_w, d_w[i], footprint_per_m[i], &t)) {
              EXPECT_LT(t_row[i], 0.0);
              continue;
            }
            EXPECT_TRUE(sameBits(t_row[i], t)) << "ray " << i;
            ASSERT_TRUE(exact.plan(o_w, d_w[i], footprint_per_m[i], &march));
            const auto gap = [&](double tt) {
              const Vec3 p = o_w + tt * d_w[i];
              return p.z() - heights.sampleLevel(march.level, p.x(), p.y());
            };
            ++rays;
            ASSERT_GE(t, march.t_top);
            ASSERT_LE(t, march.t_bottom);
            if (t > march.t_top && t < march.t_bottom) {
              EXPECT_NEAR(gap(t), 0.0, 1e-6) << "ray " << i << " at " << height_m << " m";
              ++on_surface;
            }
            at_top += t == march.t_top;
            at_bottom += t == march.t_bottom;
            double first_below = march.t_bottom;
            for (double tt = march.t_top; tt < t - 1e-6; tt += 5e-5) {
              if (gap(tt) < -1e-6) {
                first_below = tt;
                break;
              }
            }
            EXPECT_GE(first_below, t - 1e-6) << "ray " << i << " at " << height_m << " m";
            double t_march = 0.0;
            marched.intersect(o_w, d_w[i], footprint_per_m[i], &t_march);
            march_behind += t_march > t + 0.01;
          }
        }
      }
    }
    EXPECT_EQ(rays, 2u * 4 * 2 * (161 - 2));  // offsets x heights x rows, less two per row
    if (lawn) {
      // All but the rays from 0.05 m, which start inside the grass (range t_top = 0).
      EXPECT_GT(on_surface, rays * 7 / 10);
      EXPECT_GT(march_behind, rays / 50);
    } else {
      // The squares: rays that meet the slab's top on a high square or reach the bare ground.
      EXPECT_GT(at_top, rays / 20);
      EXPECT_GT(at_bottom, rays / 20);
    }
  }
}

TEST(Heightfield, NeedsHeights) {
  EXPECT_THROW(Heightfield(MipTexture(), kMaxHeightM, ReliefIntersection::kExact),
               std::invalid_argument);
}

TEST(Heightfield, LawnSceneCastsRowsThroughItsHeightfield) {
  // Through the scene, as the renderer calls it: intersectAll against one ray at a time.
  SceneParams params;
  params.texture_size = 256;
  const auto lawn = Scene::create(SceneType::kLawn, params, 7);
  std::mt19937_64 rng(5);
  const size_t n = 643;
  for (const double height_m : {0.35, 6.0}) {
    const Vec3 o_w(1.5, -1.0, height_m);
    const std::vector<Vec3> d_w = fanOfRays(&rng, n);
    const std::vector<double> footprint_per_m(n, 1.5e-3);
    std::vector<double> t(n);
    lawn->intersectAll(o_w, d_w.data(), footprint_per_m.data(), n, t.data());
    for (size_t i = 0; i < n; ++i) {
      double t_single = -1.0;
      lawn->intersect(o_w, d_w[i], footprint_per_m[i], &t_single);
      EXPECT_TRUE(sameBits(t[i], t_single)) << "ray " << i;
    }
  }
}

}  // namespace
}  // namespace hvio::sim
