#include "sim/heightfield.h"

#include <algorithm>
#include <cmath>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define HVIO_HEIGHTFIELD_AVX2 1
#include <immintrin.h>
#endif

namespace hvio::sim {
namespace {

#ifdef HVIO_HEIGHTFIELD_AVX2

// Heightfield::march for four rays from one origin whose marches read the same level, in the
// lanes of AVX2 registers. Each lane does the scalar march's arithmetic in its order, without
// fused multiply-adds (the target is avx2 alone), so each t is bit-identical to the scalar
// one. The lanes step together until every ray has found its bracket or reached the ground.
class FourRays {
 public:
  __attribute__((target("avx2")))
  FourRays(const MipTexture& heights, int level, const Vec3& o_w, const Vec3* d_w)
      : ox_(_mm256_set1_pd(o_w.x())),
        oy_(_mm256_set1_pd(o_w.y())),
        oz_(_mm256_set1_pd(o_w.z())),
        dx_(_mm256_setr_pd(d_w[0].x(), d_w[1].x(), d_w[2].x(), d_w[3].x())),
        dy_(_mm256_setr_pd(d_w[0].y(), d_w[1].y(), d_w[2].y(), d_w[3].y())),
        dz_(_mm256_setr_pd(d_w[0].z(), d_w[1].z(), d_w[2].z(), d_w[3].z())) {
    const MipTexture::Placement placement = heights.placement();
    const MipTexture::LevelTexels level_texels = heights.levelTexels(level);
    cos_ = _mm256_set1_pd(placement.cos);
    sin_ = _mm256_set1_pd(placement.sin);
    minus_sin_ = _mm256_set1_pd(-placement.sin);
    inv_texel_ = _mm256_set1_pd(placement.inv_texel_m);
    offset_u_ = _mm256_set1_pd(placement.offset_u);
    offset_v_ = _mm256_set1_pd(placement.offset_v);
    scale_ = _mm256_set1_pd(level_texels.scale);
    texels_ = level_texels.texels;
    row_stride_ = _mm_set1_epi32(level_texels.row_stride);
    mask_ = _mm_set1_epi32(level_texels.mask);
  }

  __attribute__((target("avx2"))) void march(const Heightfield::March* marches, double* t) const {
    const __m256d t_top =
        _mm256_setr_pd(marches[0].t_top, marches[1].t_top, marches[2].t_top, marches[3].t_top);
    const __m256d t_bottom = _mm256_setr_pd(marches[0].t_bottom, marches[1].t_bottom,
                                            marches[2].t_bottom, marches[3].t_bottom);
    const __m256d dt = _mm256_setr_pd(marches[0].dt, marches[1].dt, marches[2].dt, marches[3].dt);
    const int max_steps =
        std::max({marches[0].steps, marches[1].steps, marches[2].steps, marches[3].steps});
    const __m256d steps =
        _mm256_setr_pd(marches[0].steps, marches[1].steps, marches[2].steps, marches[3].steps);
    const __m256d zero = _mm256_setzero_pd();
    __m256d t0 = t_top, g0 = gap(t0);
    // A lane is open until it has found its bracket [a, b] (gap(a) > 0 >= gap(b)) or the ground.
    const __m256d hit_top = _mm256_cmp_pd(g0, zero, _CMP_LE_OQ);
    __m256d result = _mm256_blendv_pd(t_bottom, t_top, hit_top);
    __m256d open = _mm256_andnot_pd(hit_top, _mm256_castsi256_pd(_mm256_set1_epi64x(-1)));
    __m256d bracketed = zero;
    __m256d a = zero, ga = zero, b = zero, gb = zero;
    for (int i = 1; i <= max_steps && _mm256_movemask_pd(open) != 0; ++i) {
      const __m256d step = _mm256_set1_pd(static_cast<double>(i));
      open = _mm256_and_pd(open, _mm256_cmp_pd(step, steps, _CMP_LE_OQ));
      const __m256d t1 = _mm256_add_pd(t_top, _mm256_mul_pd(step, dt));
      const __m256d g1 = gap(t1);
      const __m256d hit = _mm256_and_pd(open, _mm256_cmp_pd(g1, zero, _CMP_LE_OQ));
      a = _mm256_blendv_pd(a, t0, hit);
      ga = _mm256_blendv_pd(ga, g0, hit);
      b = _mm256_blendv_pd(b, t1, hit);
      gb = _mm256_blendv_pd(gb, g1, hit);
      bracketed = _mm256_or_pd(bracketed, hit);
      open = _mm256_andnot_pd(hit, open);
      t0 = t1;
      g0 = g1;
    }
    if (_mm256_movemask_pd(bracketed) != 0) {
      // Lanes without a bracket refine a harmless one and keep their result.
      const __m256d one = _mm256_set1_pd(1.0);
      a = _mm256_blendv_pd(t_top, a, bracketed);
      b = _mm256_blendv_pd(t_bottom, b, bracketed);
      ga = _mm256_blendv_pd(one, ga, bracketed);
      gb = _mm256_blendv_pd(_mm256_sub_pd(zero, one), gb, bracketed);
      for (int k = 0; k < 2; ++k) {
        const __m256d m = falsePosition(a, ga, b, gb);
        const __m256d gm = gap(m);
        const __m256d above = _mm256_cmp_pd(gm, zero, _CMP_GT_OQ);
        a = _mm256_blendv_pd(a, m, above);
        ga = _mm256_blendv_pd(ga, gm, above);
        b = _mm256_blendv_pd(m, b, above);
        gb = _mm256_blendv_pd(gm, gb, above);
      }
      result = _mm256_blendv_pd(result, falsePosition(a, ga, b, gb), bracketed);
    }
    _mm256_storeu_pd(t, result);
  }

 private:
  // a + (b - a) ga / (ga - gb), evaluated as the scalar march does.
  __attribute__((target("avx2"))) static __m256d falsePosition(__m256d a, __m256d ga, __m256d b,
                                                               __m256d gb) {
    return _mm256_add_pd(
        a, _mm256_div_pd(_mm256_mul_pd(_mm256_sub_pd(b, a), ga), _mm256_sub_pd(ga, gb)));
  }

  // Height of the ray above the ground at range t: o_z + t d_z - sampleLevel(level, x, y).
  __attribute__((target("avx2"))) __m256d gap(__m256d t) const {
    const __m256d x = _mm256_add_pd(ox_, _mm256_mul_pd(t, dx_));
    const __m256d y = _mm256_add_pd(oy_, _mm256_mul_pd(t, dy_));
    const __m256d u = _mm256_add_pd(
        _mm256_mul_pd(_mm256_add_pd(_mm256_mul_pd(cos_, x), _mm256_mul_pd(sin_, y)), inv_texel_),
        offset_u_);
    const __m256d v = _mm256_add_pd(
        _mm256_mul_pd(_mm256_add_pd(_mm256_mul_pd(minus_sin_, x), _mm256_mul_pd(cos_, y)),
                      inv_texel_),
        offset_v_);
    // Texel centres sit at integer + 0.5; the scale is a power of two, exact also at level 0.
    const __m256d half = _mm256_set1_pd(0.5);
    const __m256d fu = _mm256_sub_pd(_mm256_mul_pd(u, scale_), half);
    const __m256d fv = _mm256_sub_pd(_mm256_mul_pd(v, scale_), half);
    const __m256d floor_u = _mm256_floor_pd(fu), floor_v = _mm256_floor_pd(fv);
    const __m128 au = _mm256_cvtpd_ps(_mm256_sub_pd(fu, floor_u));
    const __m128 av = _mm256_cvtpd_ps(_mm256_sub_pd(fv, floor_v));
    // Integer-valued, so the conversion is exact within +-2^31 texels (thousands of km; the
    // mask keeps any index in the level).
    const __m128i one = _mm_set1_epi32(1);
    const __m128i x0 = _mm_and_si128(_mm256_cvtpd_epi32(floor_u), mask_);
    const __m128i y0 = _mm_and_si128(_mm256_cvtpd_epi32(floor_v), mask_);
    const __m128i x1 = _mm_and_si128(_mm_add_epi32(x0, one), mask_);
    const __m128i row0 = _mm_mullo_epi32(y0, row_stride_);
    const __m128i row1 = _mm_mullo_epi32(_mm_and_si128(_mm_add_epi32(y0, one), mask_), row_stride_);
    const __m128 v00 = _mm_i32gather_ps(texels_, _mm_add_epi32(row0, x0), 4);
    const __m128 v10 = _mm_i32gather_ps(texels_, _mm_add_epi32(row0, x1), 4);
    const __m128 v01 = _mm_i32gather_ps(texels_, _mm_add_epi32(row1, x0), 4);
    const __m128 v11 = _mm_i32gather_ps(texels_, _mm_add_epi32(row1, x1), 4);
    // detail::bilerp, lane by lane.
    const __m128 top = _mm_add_ps(v00, _mm_mul_ps(au, _mm_sub_ps(v10, v00)));
    const __m128 bottom = _mm_add_ps(v01, _mm_mul_ps(au, _mm_sub_ps(v11, v01)));
    const __m128 height = _mm_add_ps(top, _mm_mul_ps(av, _mm_sub_ps(bottom, top)));
    return _mm256_sub_pd(_mm256_add_pd(oz_, _mm256_mul_pd(t, dz_)), _mm256_cvtps_pd(height));
  }

  __m256d ox_, oy_, oz_, dx_, dy_, dz_;
  __m256d cos_, sin_, minus_sin_, inv_texel_, offset_u_, offset_v_, scale_;
  const float* texels_;
  __m128i row_stride_, mask_;
};

// The only entry from code built for any x86-64: no AVX type crosses it.
__attribute__((target("avx2"))) void marchFourRays(const MipTexture& heights,
                                                   const Heightfield::March* marches,
                                                   const Vec3& o_w, const Vec3* d_w, double* t) {
  FourRays(heights, marches[0].level, o_w, d_w).march(marches, t);
}

#endif

}  // namespace

bool Heightfield::marchesFourRaysAtOnce() {
#ifdef HVIO_HEIGHTFIELD_AVX2
  return __builtin_cpu_supports("avx2");
#else
  return false;
#endif
}

bool Heightfield::plan(const Vec3& o, const Vec3& d, double footprint_per_m, March* march) const {
  if (d.z() > -1e-6 || o.z() <= 0.0) return false;
  march->t_top = std::max(0.0, (o.z() - max_height_m_) / -d.z());
  march->t_bottom = o.z() / -d.z();
  // Level of detail from the range at the top of the slab. The filtered heightfield is smooth
  // on the scale of its level's texel; steps of two texels only miss grazing hits on detail
  // finer than the pixel footprint.
  const double fp = std::max(footprint_per_m * march->t_top, 1e-6);
  march->level = heights_.coarserLevel(std::log2(fp));
  const double step_xy = 2.0 * std::max(fp, heights_.texelSize());
  const double horizontal = (march->t_bottom - march->t_top) * std::hypot(d.x(), d.y());
  march->steps = std::clamp(static_cast<int>(std::ceil(horizontal / step_xy)), 1, 96);
  march->dt = (march->t_bottom - march->t_top) / march->steps;
  return true;
}

double Heightfield::march(const March& march, const Vec3& o, const Vec3& d) const {
  auto gap = [&](double tt) {
    return o.z() + tt * d.z() -
           heights_.sampleLevel(march.level, o.x() + tt * d.x(), o.y() + tt * d.y());
  };
  double t0 = march.t_top, g0 = gap(t0);
  if (g0 <= 0.0) return t0;
  for (int i = 1; i <= march.steps; ++i) {
    const double t1 = march.t_top + i * march.dt;
    const double g1 = gap(t1);
    if (g1 <= 0.0) {
      // Regula falsi inside the bracket [t0, t1].
      double a = t0, ga = g0, b = t1, gb = g1;
      for (int k = 0; k < 2; ++k) {
        const double m = a + (b - a) * ga / (ga - gb);
        const double gm = gap(m);
        if (gm > 0.0) {
          a = m;
          ga = gm;
        } else {
          b = m;
          gb = gm;
        }
      }
      return a + (b - a) * ga / (ga - gb);
    }
    t0 = t1;
    g0 = g1;
  }
  return march.t_bottom;
}

bool Heightfield::intersect(const Vec3& o_w, const Vec3& d_w, double footprint_per_m,
                            double* t) const {
  March m{};
  if (!plan(o_w, d_w, footprint_per_m, &m)) return false;
  *t = march(m, o_w, d_w);
  return true;
}

void Heightfield::intersect(const Vec3& o_w, const Vec3* d_w, const double* footprint_per_m,
                            size_t n, double* t) const {
  auto one_ray = [&](size_t i) {
    if (!intersect(o_w, d_w[i], footprint_per_m[i], &t[i])) t[i] = -1.0;
  };
  size_t i = 0;
#ifdef HVIO_HEIGHTFIELD_AVX2
  if (marchesFourRaysAtOnce()) {
    March marches[4];
    for (; i + 4 <= n; i += 4) {
      // Four rays march together if all meet the slab and read the same level (neighbouring
      // pixels but where the footprint crosses a power of two).
      bool together = true;
      for (size_t k = 0; k < 4 && together; ++k) {
        together = plan(o_w, d_w[i + k], footprint_per_m[i + k], &marches[k]) &&
                   marches[k].level == marches[0].level;
      }
      if (together) {
        marchFourRays(heights_, marches, o_w, d_w + i, t + i);
      } else {
        for (size_t k = i; k < i + 4; ++k) one_ray(k);
      }
    }
  }
#endif
  for (; i < n; ++i) one_ray(i);
}

}  // namespace hvio::sim
