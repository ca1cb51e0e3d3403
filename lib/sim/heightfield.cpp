#include "sim/heightfield.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <utility>

#include "sim/texture_avx2.h"

namespace hvio::sim {
namespace {

#ifdef HVIO_SIM_AVX2

// Heightfield::march for four rays from one origin whose marches read the same level, in the
// lanes of AVX2 registers (sim/texture_avx2.h), so each t is bit-identical to the scalar one. The
// lanes step together until every ray has found its bracket or reached the ground.
class FourRays {
 public:
  HVIO_SIM_AVX2_TARGET FourRays(const MipTexture& heights, int level, const Vec3& o_w,
                                const Vec3* d_w)
      : placement_(heights),
        level_(heights.levelTexels(level)),
        ox_(_mm256_set1_pd(o_w.x())),
        oy_(_mm256_set1_pd(o_w.y())),
        oz_(_mm256_set1_pd(o_w.z())),
        dx_(_mm256_setr_pd(d_w[0].x(), d_w[1].x(), d_w[2].x(), d_w[3].x())),
        dy_(_mm256_setr_pd(d_w[0].y(), d_w[1].y(), d_w[2].y(), d_w[3].y())),
        dz_(_mm256_setr_pd(d_w[0].z(), d_w[1].z(), d_w[2].z(), d_w[3].z())) {}

  HVIO_SIM_AVX2_TARGET void march(const Heightfield::March* marches, double* t) const {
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
      gb = _mm256_blendv_pd(_mm256_set1_pd(-1.0), gb, bracketed);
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
  HVIO_SIM_AVX2_TARGET static __m256d falsePosition(__m256d a, __m256d ga, __m256d b, __m256d gb) {
    return _mm256_add_pd(
        a, _mm256_div_pd(_mm256_mul_pd(_mm256_sub_pd(b, a), ga), _mm256_sub_pd(ga, gb)));
  }

  // Height of the ray above the ground at range t: o_z + t d_z - sampleLevel(level, x, y).
  HVIO_SIM_AVX2_TARGET __m256d gap(__m256d t) const {
    __m256d u, v;
    placement_(_mm256_add_pd(ox_, _mm256_mul_pd(t, dx_)), _mm256_add_pd(oy_, _mm256_mul_pd(t, dy_)),
               &u, &v);
    return _mm256_sub_pd(_mm256_add_pd(oz_, _mm256_mul_pd(t, dz_)),
                         _mm256_cvtps_pd(avx2::bilinear(level_, u, v)));
  }

  avx2::TexelPlacement placement_;
  MipTexture::LevelTexels level_;
  __m256d ox_, oy_, oz_, dx_, dy_, dz_;
};

// The only entry from code built for any x86-64: no AVX type crosses it.
HVIO_SIM_AVX2_TARGET void marchFourRays(const MipTexture& heights,
                                        const Heightfield::March* marches, const Vec3& o_w,
                                        const Vec3* d_w, double* t) {
  FourRays(heights, marches[0].level, o_w, d_w).march(marches, t);
}

#endif

}  // namespace

Heightfield::Heightfield(MipTexture heights, double max_height_m, ReliefIntersection mode)
    : heights_(std::move(heights)), max_height_m_(max_height_m), mode_(mode), four_lanes_(false) {
  if (heights_.levelCount() == 0) throw std::invalid_argument("heightfield without heights");
#ifdef HVIO_SIM_AVX2
  four_lanes_ =
      mode_ == ReliefIntersection::kMarch && avx2::cpuHasAvx2() && avx2::gathersReach(heights_);
#endif
}

bool Heightfield::plan(const Vec3& o_w, const Vec3& d_w, double footprint_per_m,
                       March* march) const {
  if (d_w.z() > -1e-6 || o_w.z() <= 0.0) return false;
  march->t_top = std::max(0.0, (o_w.z() - max_height_m_) / -d_w.z());
  march->t_bottom = o_w.z() / -d_w.z();
  // Level of detail from the range at the top of the slab; steps of 2 max(footprint, level-0
  // texel), one to two texels of that level. They jump over blades narrower than a step: 4-13 %
  // of a hovering camera's rays meet the grass more than 1 cm too far (lib/sim/README.md,
  // Speed).
  const double fp = std::max(footprint_per_m * march->t_top, 1e-6);
  march->level = heights_.coarserLevel(std::log2(fp));
  const double step_xy = 2.0 * std::max(fp, heights_.texelSize());
  const double horizontal = (march->t_bottom - march->t_top) * std::hypot(d_w.x(), d_w.y());
  march->steps = std::clamp(static_cast<int>(std::ceil(horizontal / step_xy)), 1, 96);
  march->dt = (march->t_bottom - march->t_top) / march->steps;
  return true;
}

double Heightfield::march(const March& march, const Vec3& o_w, const Vec3& d_w) const {
  auto gap = [&](double tt) {
    return o_w.z() + tt * d_w.z() -
           heights_.sampleLevel(march.level, o_w.x() + tt * d_w.x(), o_w.y() + tt * d_w.y());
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

double Heightfield::firstCrossing(const March& march, const Vec3& o_w, const Vec3& d_w) const {
  // In the level's cell coordinates (texel centres at integers, sim/texture.h) the ray's ground
  // track is (x0 + t dx, y0 + t dy); a digital differential analyser visits the cells it
  // crosses in order. Over a cell with corner heights h00, h10, h01, h11 the surface is
  // h00 + a ha + b hb + a b hab at the fractions (a, b), so the ray's height above it is a
  // quadratic in the range, whose first root in the cell is the hit. The walk visits every
  // cell the ray passes over inside the slab: its cost grows with the ray's horizontal run
  // there (0.2 m / tan(elevation) over the level's texel), unbounded towards the horizon.
  const MipTexture::Placement place = heights_.placement();
  const MipTexture::LevelTexels level = heights_.levelTexels(march.level);
  const double per_m = place.inv_texel_m * level.scale;
  const double x0 =
      ((place.cos * o_w.x() + place.sin * o_w.y()) * place.inv_texel_m + place.offset_u) *
          level.scale -
      0.5;
  const double y0 =
      ((-place.sin * o_w.x() + place.cos * o_w.y()) * place.inv_texel_m + place.offset_v) *
          level.scale -
      0.5;
  const double dx = (place.cos * d_w.x() + place.sin * d_w.y()) * per_m;
  const double dy = (-place.sin * d_w.x() + place.cos * d_w.y()) * per_m;
  const double inf = std::numeric_limits<double>::infinity();
  int64_t ix = detail::floorToInt(x0 + march.t_top * dx);
  int64_t iy = detail::floorToInt(y0 + march.t_top * dy);
  // Ranges at which the track enters the next column and the next row of cells.
  const int step_x = dx > 0.0 ? 1 : -1, step_y = dy > 0.0 ? 1 : -1;
  double t_next_x = dx != 0.0 ? (static_cast<double>(ix + (dx > 0.0)) - x0) / dx : inf;
  double t_next_y = dy != 0.0 ? (static_cast<double>(iy + (dy > 0.0)) - y0) / dy : inf;
  const double t_cell_x = dx != 0.0 ? std::abs(1.0 / dx) : inf;
  const double t_cell_y = dy != 0.0 ? std::abs(1.0 / dy) : inf;
  for (double t_in = march.t_top;;) {
    const double t_out = std::min({t_next_x, t_next_y, march.t_bottom});
    const int c0 = static_cast<int>(ix & level.mask), r0 = static_cast<int>(iy & level.mask);
    const float* row0 = level.texels + static_cast<ptrdiff_t>(r0) * level.row_stride;
    const float* row1 =
        level.texels + static_cast<ptrdiff_t>((r0 + 1) & level.mask) * level.row_stride;
    const int c1 = (c0 + 1) & level.mask;
    const double h00 = row0[c0], h10 = row0[c1], h01 = row1[c0], h11 = row1[c1];
    // The ray descends: above the highest corner where it leaves the cell, it misses it.
    if (o_w.z() + t_out * d_w.z() <= std::max({h00, h10, h01, h11})) {
      const double a = x0 + t_in * dx - static_cast<double>(ix);
      const double b = y0 + t_in * dy - static_cast<double>(iy);
      const double ha = h10 - h00, hb = h01 - h00, hab = h11 - h10 - h01 + h00;
      // gap(s) = g0 + g1 s + g2 s^2 at range t_in + s.
      const double g0 = o_w.z() + t_in * d_w.z() - (h00 + a * ha + b * hb + a * b * hab);
      if (g0 <= 0.0) return t_in;
      const double g1 = d_w.z() - (dx * ha + dy * hb + (a * dy + b * dx) * hab);
      const double g2 = -dx * dy * hab;
      const double length = t_out - t_in;
      double s = inf;
      if (std::abs(g2) * length <= 1e-12 * std::abs(g1)) {
        if (g1 < 0.0) s = -g0 / g1;
      } else if (const double disc = g1 * g1 - 4.0 * g2 * g0; disc >= 0.0) {
        // Both roots without cancellation; g0 > 0 keeps q away from 0.
        const double q = -0.5 * (g1 + std::copysign(std::sqrt(disc), g1));
        for (const double root : {q / g2, g0 / q}) {
          if (root >= 0.0 && root < s) s = root;
        }
      }
      if (s <= length) return std::min(t_in + s, t_out);
    }
    if (t_out >= march.t_bottom) return march.t_bottom;
    t_in = t_out;
    if (t_next_x < t_next_y) {
      ix += step_x;
      t_next_x += t_cell_x;
    } else {
      iy += step_y;
      t_next_y += t_cell_y;
    }
  }
}

bool Heightfield::intersect(const Vec3& o_w, const Vec3& d_w, double footprint_per_m,
                            double* t) const {
  March m{};
  if (!plan(o_w, d_w, footprint_per_m, &m)) return false;
  *t = mode_ == ReliefIntersection::kExact ? firstCrossing(m, o_w, d_w) : march(m, o_w, d_w);
  return true;
}

size_t Heightfield::intersectAll(const Vec3& o_w, const Vec3* d_w, const double* footprint_per_m,
                                 size_t n, double* t) const {
  size_t i = 0, in_fours = 0;
#ifdef HVIO_SIM_AVX2
  if (four_lanes_) {
    March marches[4];
    bool planned[4];
    for (; i + 4 <= n; i += 4) {
      for (size_t k = 0; k < 4; ++k) {
        planned[k] = plan(o_w, d_w[i + k], footprint_per_m[i + k], &marches[k]);
      }
      const bool together = planned[0] && planned[1] && planned[2] && planned[3] &&
                            marches[1].level == marches[0].level &&
                            marches[2].level == marches[0].level &&
                            marches[3].level == marches[0].level;
      if (together) {
        marchFourRays(heights_, marches, o_w, d_w + i, t + i);
        in_fours += 4;
        continue;
      }
      for (size_t k = 0; k < 4; ++k) {
        t[i + k] = planned[k] ? march(marches[k], o_w, d_w[i + k]) : -1.0;
      }
    }
  }
#endif
  for (; i < n; ++i) {
    if (!intersect(o_w, d_w[i], footprint_per_m[i], &t[i])) t[i] = -1.0;
  }
  return in_fours;
}

}  // namespace hvio::sim
