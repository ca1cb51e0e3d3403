// MipTexture sampling at four points in the lanes of AVX2 registers, bit-identical to the
// scalar sampling: each lane does the scalar arithmetic in its order. That holds as long as
// neither side fuses multiply-adds (hvio_sim is built with -ffp-contract=off) and nothing is
// built with -ffast-math. Internal to lib/sim: use what it declares under #ifdef HVIO_SIM_AVX2,
// and only from functions with HVIO_SIM_AVX2_TARGET behind cpuHasAvx2().
#pragma once

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define HVIO_SIM_AVX2 1
#define HVIO_SIM_AVX2_TARGET __attribute__((target("avx2")))
#include <immintrin.h>

#include <cstdint>

#include "sim/texture.h"

namespace hvio::sim::avx2 {

inline bool cpuHasAvx2() { return __builtin_cpu_supports("avx2"); }

// Whether the texture's texel indices fit the gathers' int32 (sides up to 32768 texels).
inline bool gathersReach(const MipTexture& texture) {
  const MipTexture::LevelTexels level0 = texture.levelTexels(0);
  return (static_cast<int64_t>(level0.mask) + 1) * level0.row_stride <= INT32_MAX;
}

// MipTexture::texelCoordinates for four points.
class TexelPlacement {
 public:
  HVIO_SIM_AVX2_TARGET explicit TexelPlacement(const MipTexture& texture) {
    const MipTexture::Placement p = texture.placement();
    cos_ = _mm256_set1_pd(p.cos);
    sin_ = _mm256_set1_pd(p.sin);
    minus_sin_ = _mm256_set1_pd(-p.sin);
    inv_texel_ = _mm256_set1_pd(p.inv_texel_m);
    offset_u_ = _mm256_set1_pd(p.offset_u);
    offset_v_ = _mm256_set1_pd(p.offset_v);
  }
  HVIO_SIM_AVX2_TARGET void operator()(__m256d x_m, __m256d y_m, __m256d* u, __m256d* v) const {
    *u = _mm256_add_pd(
        _mm256_mul_pd(_mm256_add_pd(_mm256_mul_pd(cos_, x_m), _mm256_mul_pd(sin_, y_m)),
                      inv_texel_),
        offset_u_);
    *v = _mm256_add_pd(
        _mm256_mul_pd(_mm256_add_pd(_mm256_mul_pd(minus_sin_, x_m), _mm256_mul_pd(cos_, y_m)),
                      inv_texel_),
        offset_v_);
  }

 private:
  __m256d cos_, sin_, minus_sin_, inv_texel_, offset_u_, offset_v_;
};

// |x| (std::abs: the sign bit cleared).
HVIO_SIM_AVX2_TARGET inline __m256d abs(__m256d x) {
  return _mm256_andnot_pd(_mm256_set1_pd(-0.0), x);
}

// i - size floor(i / size) for integer-valued i.
HVIO_SIM_AVX2_TARGET inline __m256d wrapIndex(__m256d i, __m256d size, __m256d inv_size) {
  return _mm256_sub_pd(i, _mm256_mul_pd(size, _mm256_floor_pd(_mm256_mul_pd(i, inv_size))));
}

// The texel indices of a level for four integer-valued coordinates i, modulo the level's size
// as the scalar int64 & mask: wrapped in double first (exact: integers and powers of two below
// 2^53), so that they fit int32 wherever the point is; a NaN converts to INT_MIN, which the
// mask turns into texel 0.
HVIO_SIM_AVX2_TARGET inline __m128i wrapTexel(const MipTexture::LevelTexels& level, __m256d i) {
  const double size = static_cast<double>(level.mask) + 1.0;
  return _mm_and_si128(
      _mm256_cvtpd_epi32(wrapIndex(i, _mm256_set1_pd(size), _mm256_set1_pd(1.0 / size))),
      _mm_set1_epi32(level.mask));
}

// The texels of the cells whose first corner is texel (x0, y0) of a level (wrapTexel indices):
// v00 there, v10 next in x, v01 next in y, v11.
struct CellCorners {
  __m128 v00, v10, v01, v11;
};
HVIO_SIM_AVX2_TARGET inline CellCorners cellCorners(const MipTexture::LevelTexels& level,
                                                    __m128i x0, __m128i y0) {
  const __m128i one = _mm_set1_epi32(1), mask = _mm_set1_epi32(level.mask);
  const __m128i row_stride = _mm_set1_epi32(level.row_stride);
  const __m128i x1 = _mm_and_si128(_mm_add_epi32(x0, one), mask);
  const __m128i row0 = _mm_mullo_epi32(y0, row_stride);
  const __m128i row1 = _mm_mullo_epi32(_mm_and_si128(_mm_add_epi32(y0, one), mask), row_stride);
  return {_mm_i32gather_ps(level.texels, _mm_add_epi32(row0, x0), 4),
          _mm_i32gather_ps(level.texels, _mm_add_epi32(row0, x1), 4),
          _mm_i32gather_ps(level.texels, _mm_add_epi32(row1, x0), 4),
          _mm_i32gather_ps(level.texels, _mm_add_epi32(row1, x1), 4)};
}

// MipTexture::bilinear for four points of one level, (u, v) in level-0 texel coordinates (the
// scale to the level is a power of two: exact, also at level 0 where the scalar code skips it).
HVIO_SIM_AVX2_TARGET inline __m128 bilinear(const MipTexture::LevelTexels& level, __m256d u,
                                            __m256d v) {
  // Texel centres sit at integer + 0.5.
  const __m256d half = _mm256_set1_pd(0.5), scale = _mm256_set1_pd(level.scale);
  const __m256d fu = _mm256_sub_pd(_mm256_mul_pd(u, scale), half);
  const __m256d fv = _mm256_sub_pd(_mm256_mul_pd(v, scale), half);
  const __m256d floor_u = _mm256_floor_pd(fu), floor_v = _mm256_floor_pd(fv);
  const __m128 au = _mm256_cvtpd_ps(_mm256_sub_pd(fu, floor_u));
  const __m128 av = _mm256_cvtpd_ps(_mm256_sub_pd(fv, floor_v));
  const CellCorners c = cellCorners(level, wrapTexel(level, floor_u), wrapTexel(level, floor_v));
  // detail::bilerp.
  const __m128 top = _mm_add_ps(c.v00, _mm_mul_ps(au, _mm_sub_ps(c.v10, c.v00)));
  const __m128 bottom = _mm_add_ps(c.v01, _mm_mul_ps(au, _mm_sub_ps(c.v11, c.v01)));
  return _mm_add_ps(top, _mm_mul_ps(av, _mm_sub_ps(bottom, top)));
}

}  // namespace hvio::sim::avx2

#endif
