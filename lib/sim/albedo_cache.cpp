#include "sim/albedo_cache.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace hvio::sim {
namespace {

constexpr size_t kTileBytes = sizeof(float) * AlbedoCache::kStride * AlbedoCache::kStride;
uint64_t tileKey(int level, int64_t tile_x, int64_t tile_y) {
  // 29 bits per tile index cover +-2^28 tiles, +-4194 km at level 0: far beyond any scenario.
  constexpr uint64_t kMask = (1ull << 29) - 1;
  return (static_cast<uint64_t>(level) << 58) | ((static_cast<uint64_t>(tile_x) & kMask) << 29) |
         (static_cast<uint64_t>(tile_y) & kMask);
}

}  // namespace

AlbedoCache::AlbedoCache(const Scene& scene, size_t max_bytes)
    : scene_(scene), max_tiles_(std::max<size_t>(max_bytes / kTileBytes, 2 * kLevels)) {
  for (int level = 0; level < kLevels; ++level) inv_texel_m_[level] = 1.0 / texelM(level);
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
