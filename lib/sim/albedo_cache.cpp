#include "sim/albedo_cache.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "sim/texture_avx2.h"

namespace hvio::sim {
namespace {

constexpr size_t kTileBytes = sizeof(float) * AlbedoCache::kStride * AlbedoCache::kStride;
uint64_t tileKey(int level, int64_t tile_x, int64_t tile_y) {
  // 29 bits per tile index cover +-2^28 tiles, +-4194 km at level 0: far beyond any scenario.
  constexpr uint64_t kMask = (1ull << 29) - 1;
  return (static_cast<uint64_t>(level) << 58) | ((static_cast<uint64_t>(tile_x) & kMask) << 29) |
         (static_cast<uint64_t>(tile_y) & kMask);
}

#ifdef HVIO_SIM_AVX2

// Four lookups' reads of one level that share a tile: the tile, the texels' offsets in it
// (first corner) and the fractions between texels.
struct FourTexels {
  int64_t tile_x, tile_y;
  alignas(16) int32_t offset[4];
  alignas(16) float au[4], av[4];
};
struct FourLookups {
  int level;  // the finer of the two blended levels
  alignas(32) double w[4];
  FourTexels texels[2];  // of level and level + 1
};

// All four lanes equal to lane 0.
HVIO_SIM_AVX2_TARGET bool sameLanes(__m256d x) {
  const __m256d first = _mm256_permute4x64_pd(x, 0);
  return _mm256_movemask_pd(_mm256_cmp_pd(x, first, _CMP_EQ_OQ)) == 0xf;
}

// AlbedoCache::Reader::albedo for four points up to the texel reads, its arithmetic lane by lane
// (std::max(a, b) as _mm256_max_pd(b, a); floors of doubles for the int64 floors and shifts, exact
// below 2^53); false unless the four blend the same two levels strictly between the first and
// the last and read one tile of each. An entry from code built for any x86-64.
HVIO_SIM_AVX2_TARGET bool planFourLookups(const double* inv_texel_m, const double* x_m,
                                          const double* y_m, const double* footprint_m,
                                          FourLookups* plan) {
  // detail::fastLog2, the exponent through the low 32 bits of each lane.
  const __m256d fp = _mm256_max_pd(_mm256_set1_pd(1e-12), _mm256_loadu_pd(footprint_m));
  const __m256i bits = _mm256_castpd_si256(fp);
  const __m256i biased = _mm256_srli_epi64(bits, 52);
  const __m128i low = _mm256_castsi256_si128(
      _mm256_permutevar8x32_epi32(biased, _mm256_setr_epi32(0, 2, 4, 6, 0, 2, 4, 6)));
  const __m256d exponent = _mm256_cvtepi32_pd(
      _mm_sub_epi32(_mm_and_si128(low, _mm_set1_epi32(0x7ff)), _mm_set1_epi32(1023)));
  const __m256d m = _mm256_castsi256_pd(
      _mm256_or_si256(_mm256_and_si256(bits, _mm256_set1_epi64x(0x000fffffffffffffll)),
                      _mm256_set1_epi64x(0x3ff0000000000000ll)));
  const __m256d one = _mm256_set1_pd(1.0);
  const __m256d t = _mm256_div_pd(_mm256_sub_pd(m, one), _mm256_add_pd(m, one));
  const __m256d t2 = _mm256_mul_pd(t, t);
  const double* c = detail::kLog2Series;
  __m256d series = _mm256_set1_pd(c[4]);
  for (int k = 3; k >= 0; --k)
    series = _mm256_add_pd(_mm256_set1_pd(c[k]), _mm256_mul_pd(t2, series));
  const __m256d lod =
      _mm256_sub_pd(_mm256_add_pd(exponent, _mm256_mul_pd(t, series)),
                    _mm256_set1_pd(static_cast<double>(AlbedoCache::kLevel0Log2TexelM)));
  const __m256d inside =
      _mm256_and_pd(_mm256_cmp_pd(lod, _mm256_setzero_pd(), _CMP_GT_OQ),
                    _mm256_cmp_pd(lod, _mm256_set1_pd(AlbedoCache::kLevels - 1), _CMP_LT_OQ));
  const __m256d level = _mm256_floor_pd(lod);  // the int conversion of a positive lod
  if (_mm256_movemask_pd(inside) != 0xf || !sameLanes(level)) return false;
  plan->level = static_cast<int>(_mm256_cvtsd_f64(level));
  _mm256_store_pd(plan->w, _mm256_sub_pd(lod, level));
  const __m256d x = _mm256_loadu_pd(x_m), y = _mm256_loadu_pd(y_m);
  const __m256d half = _mm256_set1_pd(0.5), tile = _mm256_set1_pd(AlbedoCache::kTileTexels);
  const __m256d inv_tile = _mm256_set1_pd(1.0 / AlbedoCache::kTileTexels);
  for (int k = 0; k < 2; ++k) {
    const __m256d inv_texel = _mm256_set1_pd(inv_texel_m[plan->level + k]);
    const __m256d u = _mm256_sub_pd(_mm256_mul_pd(x, inv_texel), half);
    const __m256d v = _mm256_sub_pd(_mm256_mul_pd(y, inv_texel), half);
    const __m256d iu = _mm256_floor_pd(u), iv = _mm256_floor_pd(v);
    const __m256d tile_x = _mm256_floor_pd(_mm256_mul_pd(iu, inv_tile));
    const __m256d tile_y = _mm256_floor_pd(_mm256_mul_pd(iv, inv_tile));
    if (!sameLanes(tile_x) || !sameLanes(tile_y)) return false;
    FourTexels& texels = plan->texels[k];
    texels.tile_x = static_cast<int64_t>(_mm256_cvtsd_f64(tile_x));
    texels.tile_y = static_cast<int64_t>(_mm256_cvtsd_f64(tile_y));
    const __m256d column = _mm256_sub_pd(iu, _mm256_mul_pd(tile_x, tile));
    const __m256d row = _mm256_sub_pd(iv, _mm256_mul_pd(tile_y, tile));
    _mm_store_si128(reinterpret_cast<__m128i*>(texels.offset),
                    _mm256_cvtpd_epi32(_mm256_add_pd(
                        _mm256_mul_pd(row, _mm256_set1_pd(AlbedoCache::kStride)), column)));
    _mm_store_ps(texels.au, _mm256_cvtpd_ps(_mm256_sub_pd(u, iu)));
    _mm_store_ps(texels.av, _mm256_cvtpd_ps(_mm256_sub_pd(v, iv)));
  }
  return true;
}

// The reads and blends of planned lookups from the tiles of their two levels, as
// planFourLookups. An entry from code built for any x86-64.
HVIO_SIM_AVX2_TARGET void readFourLookups(const FourLookups& plan, const float* const* tiles,
                                          double* albedo) {
  __m256d value[2];
  for (int k = 0; k < 2; ++k) {
    const FourTexels& texels = plan.texels[k];
    const __m128i offset = _mm_load_si128(reinterpret_cast<const __m128i*>(texels.offset));
    const __m128i next_row = _mm_add_epi32(offset, _mm_set1_epi32(AlbedoCache::kStride));
    const __m128i one = _mm_set1_epi32(1);
    const __m128 v00 = _mm_i32gather_ps(tiles[k], offset, 4);
    const __m128 v10 = _mm_i32gather_ps(tiles[k], _mm_add_epi32(offset, one), 4);
    const __m128 v01 = _mm_i32gather_ps(tiles[k], next_row, 4);
    const __m128 v11 = _mm_i32gather_ps(tiles[k], _mm_add_epi32(next_row, one), 4);
    // detail::bilerp.
    const __m128 au = _mm_load_ps(texels.au), av = _mm_load_ps(texels.av);
    const __m128 top = _mm_add_ps(v00, _mm_mul_ps(au, _mm_sub_ps(v10, v00)));
    const __m128 bottom = _mm_add_ps(v01, _mm_mul_ps(au, _mm_sub_ps(v11, v01)));
    value[k] = _mm256_cvtps_pd(_mm_add_ps(top, _mm_mul_ps(av, _mm_sub_ps(bottom, top))));
  }
  _mm256_storeu_pd(albedo,
                   _mm256_add_pd(value[0], _mm256_mul_pd(_mm256_load_pd(plan.w),
                                                         _mm256_sub_pd(value[1], value[0]))));
}

#endif

}  // namespace

AlbedoCache::AlbedoCache(const Scene& scene, size_t max_bytes)
    : scene_(scene), max_tiles_(std::max<size_t>(max_bytes / kTileBytes, 2 * kLevels)) {
  for (int level = 0; level < kLevels; ++level) inv_texel_m_[level] = 1.0 / texelM(level);
#ifdef HVIO_SIM_AVX2
  four_lanes_ = avx2::cpuHasAvx2();
#endif
}

bool AlbedoCache::Reader::albedoFour(const double* x_m, const double* y_m,
                                     const double* footprint_m, double* albedo) {
#ifdef HVIO_SIM_AVX2
  FourLookups plan;
  if (cache_.four_lanes_ && planFourLookups(cache_.inv_texel_m_, x_m, y_m, footprint_m, &plan)) {
    const float* tiles[2];
    for (int k = 0; k < 2; ++k) {
      tiles[k] = tileTexels(plan.level + k, plan.texels[k].tile_x, plan.texels[k].tile_y);
    }
    readFourLookups(plan, tiles, albedo);
    return true;
  }
#endif
  for (int k = 0; k < 4; ++k) albedo[k] = this->albedo(x_m[k], y_m[k], footprint_m[k]);
  return false;
}

size_t AlbedoCache::tileCount() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return tiles_.size();
}

size_t AlbedoCache::evictedTiles() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return evicted_;
}

std::shared_ptr<const std::vector<float>> AlbedoCache::tile(int level, int64_t tile_x,
                                                            int64_t tile_y) const {
  const uint64_t key = tileKey(level, tile_x, tile_y);
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    const auto it = tiles_.find(key);
    if (it != tiles_.end()) {
      it->second.last_used = ++clock_;
      return it->second.texels;
    }
  }
  // Computed without the lock so that threads missing different tiles do not wait for each
  // other; two threads missing the same tile compute the same values.
  auto texels = std::make_shared<const std::vector<float>>(computeTile(level, tile_x, tile_y));
  const std::lock_guard<std::mutex> lock(mutex_);
  auto it = tiles_.find(key);  // another thread may have added it meanwhile
  if (it == tiles_.end()) {
    if (tiles_.size() >= max_tiles_) evictOldestHalf();
    it = tiles_.emplace(key, Tile{texels, 0}).first;
  }
  it->second.last_used = ++clock_;
  return it->second.texels;
}

std::vector<float> AlbedoCache::computeTile(int level, int64_t tile_x, int64_t tile_y) const {
  const double texel_m = texelM(level);
  std::vector<float> texels(static_cast<size_t>(kStride) * kStride);
  for (int j = 0; j < kStride; ++j) {
    const double y_m = (static_cast<double>(tile_y * kTileTexels + j) + 0.5) * texel_m;
    for (int i = 0; i < kStride; ++i) {
      const double x_m = (static_cast<double>(tile_x * kTileTexels + i) + 0.5) * texel_m;
      texels[static_cast<size_t>(j) * kStride + i] =
          static_cast<float>(scene_.albedo(x_m, y_m, kTexelFilter * texel_m));
    }
  }
  return texels;
}

void AlbedoCache::evictOldestHalf() const {
  std::vector<uint64_t> stamps;
  stamps.reserve(tiles_.size());
  for (const auto& [key, entry] : tiles_) stamps.push_back(entry.last_used);
  auto median = stamps.begin() + static_cast<std::ptrdiff_t>(stamps.size() / 2);
  std::nth_element(stamps.begin(), median, stamps.end());
  const uint64_t oldest_kept = *median;
  // Readers hold their current tiles by shared pointer, so erasing one they use is safe.
  for (auto it = tiles_.begin(); it != tiles_.end();) {
    if (it->second.last_used < oldest_kept) {
      it = tiles_.erase(it);
      ++evicted_;
    } else {
      ++it;
    }
  }
}

}  // namespace hvio::sim
