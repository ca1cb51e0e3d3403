// The scene's filtered albedo baked lazily into a world-aligned mip pyramid of tiles, so that
// a pixel costs one trilinear lookup instead of the scene's dozen texture samples, mixes and
// markings. The ground seen by one frame is seen again by the other camera and by the next
// frames (hover, slow flight), so each tile is computed once and reused many times.
//
// Level L has texels of 2^(kLevel0Log2TexelM + L) m with centres at (i + 1/2) texels; a texel holds
// Scene::albedo at its centre over a footprint of kTexelFilter texels. A lookup blends the two
// levels whose texels bracket the footprint (trilinear mip-mapping), as MipTexture does for
// one texture layer. Tiles are pure functions of (level, tile index): the images do not depend
// on the order of lookups, the thread count or the eviction.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <mutex>
#include <unordered_map>
#include <vector>

#include "sim/scene.h"
#include "sim/texture.h"

namespace hvio::sim {
namespace detail {

// The series 2 / ln 2 * (t + t^3 / 3 + t^5 / 5 + t^7 / 7 + t^9 / 9) = t (c0 + t^2 (c1 + ...)).
constexpr double kLog2Series[5] = {2.8853900817779268, 0.9617966939259756, 0.5770780163555854,
                                   0.41219858311113244, 0.32059889797532524};
// log2 of a positive normal number from its exponent bits and the series of
// log2((1 + t) / (1 - t)) for its mantissa m = (1 + t) / (1 - t) in [1, 2), t < 1/3: within
// 2e-6 of std::log2 at a fraction of its cost (rendering takes one per sample), and the level
// blend weight needs no more.
inline double fastLog2(double x) {
  uint64_t bits = 0;
  std::memcpy(&bits, &x, sizeof bits);
  const int exponent = static_cast<int>((bits >> 52) & 0x7ff) - 1023;
  bits = (bits & 0x000fffffffffffffull) | 0x3ff0000000000000ull;
  double m = 0.0;
  std::memcpy(&m, &bits, sizeof m);
  const double t = (m - 1.0) / (m + 1.0), t2 = t * t;
  const double* c = kLog2Series;
  const double series = c[0] + t2 * (c[1] + t2 * (c[2] + t2 * (c[3] + t2 * c[4])));
  return exponent + t * series;
}

}  // namespace detail

class AlbedoCache {
 public:
  static constexpr int kTileShift = 6;
  static constexpr int kTileTexels = 1 << kTileShift;  // tile side
  static constexpr int kStride = kTileTexels + 1;      // a row and a column for bilinear
  static constexpr int kLevels = 24;                   // 2^-12 m to 2^11 m texels
  static constexpr int kLevel0Log2TexelM = -12;
  // Half a texel: the bilinear reconstruction between texels widens the filter again, to about
  // 1.5 times the per-sample filter (standard deviations 0.43 texel against 0.29 footprint);
  // a full texel would blur more, two texels per footprint would store four times the data.
  static constexpr double kTexelFilter = 0.5;

  static double texelM(int level) { return std::ldexp(1.0, kLevel0Log2TexelM + level); }

  // max_bytes bounds the tiles the cache holds (at least two per level); each Reader may keep
  // one more per level alive. Too small a cache only recomputes tiles: it draws the same images.
  AlbedoCache(const Scene& scene, size_t max_bytes);

  // One rendering thread's view: remembers the tile each level used last, so neighbouring
  // pixels find their tile without the lock. Not shared between threads.
  class Reader {
   public:
    explicit Reader(const AlbedoCache& cache) : cache_(cache) {}
    // Mean albedo over a footprint of side footprint_m around (x, y), as Scene::albedo. Inline:
    // rendering calls it for every sample.
    double albedo(double x_m, double y_m, double footprint_m) {
      const double lod = detail::fastLog2(std::max(footprint_m, 1e-12)) - kLevel0Log2TexelM;
      if (lod <= 0.0) return bilinear(0, x_m, y_m);
      if (lod >= kLevels - 1) return bilinear(kLevels - 1, x_m, y_m);
      const int l0 = static_cast<int>(lod);
      const double w = lod - l0;
      const double a = bilinear(l0, x_m, y_m);
      return a + w * (bilinear(l0 + 1, x_m, y_m) - a);
    }

    // albedo() at four points (x_m[k], y_m[k]) with footprints footprint_m[k]: in AVX2 lanes
    // where the cache looksUpFourAtOnce() and the four blend the same two levels and read one
    // tile of each, else one by one; the same values either way. Returns whether in lanes.
    bool albedoFour(const double* x_m, const double* y_m, const double* footprint_m,
                    double* albedo);

   private:
    struct Current {
      int64_t tile_x = 0, tile_y = 0;
      std::shared_ptr<const std::vector<float>> texels;  // null before the first lookup
    };
    // The texels of a tile, fetched from the cache unless it is the tile the level read last.
    const float* tileTexels(int level, int64_t tile_x, int64_t tile_y) {
      Current& current = current_[level];
      if (!current.texels || current.tile_x != tile_x || current.tile_y != tile_y) {
        current = {tile_x, tile_y, cache_.tile(level, tile_x, tile_y)};
      }
      return current.texels->data();
    }
    // Inline: rendering calls it twice per sample.
    double bilinear(int level, double x_m, double y_m) {
      const double inv_texel = cache_.inv_texel_m_[level];
      // Texel centres sit at integer + 0.5.
      const double u = x_m * inv_texel - 0.5, v = y_m * inv_texel - 0.5;
      const int64_t iu = detail::floorToInt(u), iv = detail::floorToInt(v);
      const float au = static_cast<float>(u - static_cast<double>(iu));
      const float av = static_cast<float>(v - static_cast<double>(iv));
      // Floor division by the tile size, also for negative indices (arithmetic shift).
      const float* r0 = tileTexels(level, iu >> kTileShift, iv >> kTileShift) +
                        (iv & (kTileTexels - 1)) * kStride + (iu & (kTileTexels - 1));
      const float* r1 = r0 + kStride;
      return detail::bilerp(r0[0], r0[1], r1[0], r1[1], au, av);
    }

    const AlbedoCache& cache_;
    Current current_[kLevels];
  };

  // On an x86-64 build by GCC or Clang on a CPU with AVX2 (Reader::albedoFour).
  bool looksUpFourAtOnce() const { return four_lanes_; }
  size_t tileCount() const;
  size_t evictedTiles() const;

 private:
  struct Tile {
    std::shared_ptr<const std::vector<float>> texels;
    uint64_t last_used = 0;
  };

  std::shared_ptr<const std::vector<float>> tile(int level, int64_t tile_x, int64_t tile_y) const;
  std::vector<float> computeTile(int level, int64_t tile_x, int64_t tile_y) const;
  void evictOldestHalf() const;

  const Scene& scene_;
  double inv_texel_m_[kLevels];
  bool four_lanes_ = false;  // Reader::albedoFour in AVX2 lanes
  size_t max_tiles_;
  mutable std::mutex mutex_;
  mutable std::unordered_map<uint64_t, Tile> tiles_;
  mutable uint64_t clock_ = 0;  // counts fetches: a tile's last_used is its latest fetch
  mutable size_t evicted_ = 0;
};

// Albedo lookups of one rendering thread: through the cache if there is one, else straight
// from the scene.
class AlbedoSampler {
 public:
  AlbedoSampler(const Scene& scene, const AlbedoCache* cache) : scene_(scene) {
    if (cache != nullptr) reader_ = std::make_unique<AlbedoCache::Reader>(*cache);
  }
  double operator()(double x_m, double y_m, double footprint_m) {
    return reader_ ? reader_->albedo(x_m, y_m, footprint_m) : scene_.albedo(x_m, y_m, footprint_m);
  }
  // The same at four points (AlbedoCache::Reader::albedoFour).
  void four(const double* x_m, const double* y_m, const double* footprint_m, double* albedo) {
    if (reader_) {
      reader_->albedoFour(x_m, y_m, footprint_m, albedo);
    } else {
      for (int k = 0; k < 4; ++k) albedo[k] = scene_.albedo(x_m[k], y_m[k], footprint_m[k]);
    }
  }

 private:
  const Scene& scene_;
  std::unique_ptr<AlbedoCache::Reader> reader_;
};

}  // namespace hvio::sim
