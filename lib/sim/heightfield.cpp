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

// Heightfield::plan: rays whose z is above kMaxDownZ (horizontal or up) miss; footprints are at
// least kMinFootprintM; a march takes at most kMaxSteps steps.
constexpr double kMaxDownZ = -1e-6;
constexpr double kMinFootprintM = 1e-6;
constexpr double kMaxSteps = 96.0;

// A ray's ground track in the cell coordinates of one level (texel centres at integers,
// sim/texture.h): (x0 + t dx, y0 + t dy), with dx = (cos d_x + sin d_y) per_m and
// dy = (-sin d_x + cos d_y) per_m for the ray's direction d.
struct CellFrame {
  CellFrame(const MipTexture& heights, const MipTexture::LevelTexels& level, const Vec3& o_w)
      : place(heights.placement()),
        per_m(place.inv_texel_m * level.scale),
        x0(((place.cos * o_w.x() + place.sin * o_w.y()) * place.inv_texel_m + place.offset_u) *
               level.scale -
           0.5),
        y0(((-place.sin * o_w.x() + place.cos * o_w.y()) * place.inv_texel_m + place.offset_v) *
               level.scale -
           0.5) {}
  MipTexture::Placement place;
  double per_m, x0, y0;
};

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

// Heightfield::plan for four rays from one origin, its arithmetic lane by lane: std::max(a, b)
// is _mm256_max_pd(b, a) and std::clamp a max then a min, also for NaN. Like marchFourRays, an
// entry from code built for any x86-64: no AVX type crosses it.
HVIO_SIM_AVX2_TARGET void planFourRays(const MipTexture& heights, double max_height_m,
                                       const Vec3& o_w, const Vec3* d_w,
                                       const double* footprint_per_m, Heightfield::March* marches,
                                       bool* planned) {
  const __m256d dx = _mm256_setr_pd(d_w[0].x(), d_w[1].x(), d_w[2].x(), d_w[3].x());
  const __m256d dy = _mm256_setr_pd(d_w[0].y(), d_w[1].y(), d_w[2].y(), d_w[3].y());
  const __m256d dz = _mm256_setr_pd(d_w[0].z(), d_w[1].z(), d_w[2].z(), d_w[3].z());
  const __m256d oz = _mm256_set1_pd(o_w.z());
  const __m256d down = _mm256_xor_pd(dz, _mm256_set1_pd(-0.0));
  const __m256d t_top = _mm256_max_pd(
      _mm256_div_pd(_mm256_sub_pd(oz, _mm256_set1_pd(max_height_m)), down), _mm256_setzero_pd());
  const __m256d t_bottom = _mm256_div_pd(oz, down);
  const __m256d fp = _mm256_max_pd(_mm256_set1_pd(kMinFootprintM),
                                   _mm256_mul_pd(_mm256_loadu_pd(footprint_per_m), t_top));
  const __m256d step_xy =
      _mm256_mul_pd(_mm256_set1_pd(2.0), _mm256_max_pd(_mm256_set1_pd(heights.texelSize()), fp));
  const __m256d depth = _mm256_sub_pd(t_bottom, t_top);
  const __m256d horizontal = _mm256_mul_pd(
      depth, _mm256_sqrt_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy))));
  const __m256d steps = _mm256_min_pd(
      _mm256_set1_pd(kMaxSteps),
      _mm256_max_pd(_mm256_set1_pd(1.0), _mm256_ceil_pd(_mm256_div_pd(horizontal, step_xy))));
  const __m256d dt = _mm256_div_pd(depth, steps);
  alignas(32) double top[4], bottom[4], step_dt[4], footprint[4], step_count[4];
  _mm256_store_pd(top, t_top);
  _mm256_store_pd(bottom, t_bottom);
  _mm256_store_pd(step_dt, dt);
  _mm256_store_pd(footprint, fp);
  _mm256_store_pd(step_count, steps);
  // !(d_z > kMaxDownZ), true for NaN as in the scalar test.
  const int down_lanes =
      _mm256_movemask_pd(_mm256_cmp_pd(dz, _mm256_set1_pd(kMaxDownZ), _CMP_NGT_UQ));
  const bool above = !(o_w.z() <= 0.0);
  for (int k = 0; k < 4; ++k) {
    planned[k] = above && (down_lanes >> k & 1) != 0;
    if (!planned[k]) continue;
    marches[k] = {top[k], bottom[k], step_dt[k], static_cast<int>(step_count[k]),
                  heights.coarserLevel(footprint[k])};
  }
}

// Heightfield::firstCrossing for four rays from one origin whose walks read the same level, its
// arithmetic lane by lane (std::min and std::max as in planFourRays; the cell indices are
// integer-valued doubles, exact below 2^53). The lanes walk their cells together until every
// ray has met the surface or the ground. An entry from code built for any x86-64.
HVIO_SIM_AVX2_TARGET void firstCrossingFourRays(const MipTexture& heights, const cv::Mat4f& cells,
                                                double highest_m, const Heightfield::March* marches,
                                                const Vec3& o_w, const Vec3* d_w, double* t) {
  const MipTexture::LevelTexels level = heights.levelTexels(marches[0].level);
  const CellFrame frame(heights, level, o_w);
  const cv::Vec4f* records = cells.ptr<cv::Vec4f>();
  const __m128i cells_per_row = _mm_set1_epi32(cells.cols);
  const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0);
  const __m256d sign = _mm256_set1_pd(-0.0);
  const __m256d inf = _mm256_set1_pd(std::numeric_limits<double>::infinity());
  const __m256d wx = _mm256_setr_pd(d_w[0].x(), d_w[1].x(), d_w[2].x(), d_w[3].x());
  const __m256d wy = _mm256_setr_pd(d_w[0].y(), d_w[1].y(), d_w[2].y(), d_w[3].y());
  const __m256d dz = _mm256_setr_pd(d_w[0].z(), d_w[1].z(), d_w[2].z(), d_w[3].z());
  const __m256d cos = _mm256_set1_pd(frame.place.cos), sin = _mm256_set1_pd(frame.place.sin);
  const __m256d per_m = _mm256_set1_pd(frame.per_m);
  const __m256d dx =
      _mm256_mul_pd(_mm256_add_pd(_mm256_mul_pd(cos, wx), _mm256_mul_pd(sin, wy)), per_m);
  const __m256d dy = _mm256_mul_pd(
      _mm256_add_pd(_mm256_mul_pd(_mm256_set1_pd(-frame.place.sin), wx), _mm256_mul_pd(cos, wy)),
      per_m);
  const __m256d x0 = _mm256_set1_pd(frame.x0), y0 = _mm256_set1_pd(frame.y0);
  const __m256d oz = _mm256_set1_pd(o_w.z());
  const __m256d t_start = _mm256_max_pd(
      _mm256_div_pd(_mm256_sub_pd(oz, _mm256_set1_pd(highest_m)), _mm256_xor_pd(dz, sign)),
      _mm256_setr_pd(marches[0].t_top, marches[1].t_top, marches[2].t_top, marches[3].t_top));
  const __m256d t_bottom = _mm256_setr_pd(marches[0].t_bottom, marches[1].t_bottom,
                                          marches[2].t_bottom, marches[3].t_bottom);
  // The scalar walk's int64 cell (converted to double, so +0 for a cell 0: hence the + 0).
  __m256d ix = _mm256_add_pd(_mm256_floor_pd(_mm256_add_pd(x0, _mm256_mul_pd(t_start, dx))), zero);
  __m256d iy = _mm256_add_pd(_mm256_floor_pd(_mm256_add_pd(y0, _mm256_mul_pd(t_start, dy))), zero);
  const __m256d right = _mm256_cmp_pd(dx, zero, _CMP_GT_OQ);
  const __m256d up = _mm256_cmp_pd(dy, zero, _CMP_GT_OQ);
  const __m256d step_x = _mm256_blendv_pd(_mm256_set1_pd(-1.0), one, right);
  const __m256d step_y = _mm256_blendv_pd(_mm256_set1_pd(-1.0), one, up);
  const __m256d moves_x = _mm256_cmp_pd(dx, zero, _CMP_NEQ_UQ);
  const __m256d moves_y = _mm256_cmp_pd(dy, zero, _CMP_NEQ_UQ);
  __m256d t_next_x = _mm256_blendv_pd(
      inf, _mm256_div_pd(_mm256_sub_pd(_mm256_add_pd(ix, _mm256_and_pd(right, one)), x0), dx),
      moves_x);
  __m256d t_next_y = _mm256_blendv_pd(
      inf, _mm256_div_pd(_mm256_sub_pd(_mm256_add_pd(iy, _mm256_and_pd(up, one)), y0), dy),
      moves_y);
  const __m256d t_cell_x = _mm256_blendv_pd(inf, avx2::abs(_mm256_div_pd(one, dx)), moves_x);
  const __m256d t_cell_y = _mm256_blendv_pd(inf, avx2::abs(_mm256_div_pd(one, dy)), moves_y);
  __m256d t_in = t_start, result = zero;
  __m256d open = _mm256_castsi256_pd(_mm256_set1_epi64x(-1));
  for (;;) {
    const __m256d t_out = _mm256_min_pd(t_bottom, _mm256_min_pd(t_next_y, t_next_x));
    const __m128i cell_x = avx2::wrapTexel(level, ix), cell_y = avx2::wrapTexel(level, iy);
    alignas(16) int32_t cell[4];
    _mm_store_si128(reinterpret_cast<__m128i*>(cell),
                    _mm_add_epi32(_mm_mullo_epi32(cell_y, cells_per_row), cell_x));
    // Lane k's corners in row k, transposed: corner j of the four lanes in row j.
    __m128 c00 = _mm_loadu_ps(records[cell[0]].val), c10 = _mm_loadu_ps(records[cell[1]].val);
    __m128 c01 = _mm_loadu_ps(records[cell[2]].val), c11 = _mm_loadu_ps(records[cell[3]].val);
    _MM_TRANSPOSE4_PS(c00, c10, c01, c11);
    const __m256d h00 = _mm256_cvtps_pd(c00), h10 = _mm256_cvtps_pd(c10);
    const __m256d h01 = _mm256_cvtps_pd(c01), h11 = _mm256_cvtps_pd(c11);
    const __m256d highest = _mm256_max_pd(h11, _mm256_max_pd(h01, _mm256_max_pd(h10, h00)));
    const __m256d meets = _mm256_and_pd(
        open, _mm256_cmp_pd(_mm256_add_pd(oz, _mm256_mul_pd(t_out, dz)), highest, _CMP_LE_OQ));
    if (_mm256_movemask_pd(meets) != 0) {
      const __m256d a = _mm256_sub_pd(_mm256_add_pd(x0, _mm256_mul_pd(t_in, dx)), ix);
      const __m256d b = _mm256_sub_pd(_mm256_add_pd(y0, _mm256_mul_pd(t_in, dy)), iy);
      const __m256d ha = _mm256_sub_pd(h10, h00), hb = _mm256_sub_pd(h01, h00);
      const __m256d hab = _mm256_add_pd(_mm256_sub_pd(_mm256_sub_pd(h11, h10), h01), h00);
      const __m256d surface = _mm256_add_pd(
          _mm256_add_pd(_mm256_add_pd(h00, _mm256_mul_pd(a, ha)), _mm256_mul_pd(b, hb)),
          _mm256_mul_pd(_mm256_mul_pd(a, b), hab));
      const __m256d g0 = _mm256_sub_pd(_mm256_add_pd(oz, _mm256_mul_pd(t_in, dz)), surface);
      const __m256d g1 = _mm256_sub_pd(
          dz, _mm256_add_pd(
                  _mm256_add_pd(_mm256_mul_pd(dx, ha), _mm256_mul_pd(dy, hb)),
                  _mm256_mul_pd(_mm256_add_pd(_mm256_mul_pd(a, dy), _mm256_mul_pd(b, dx)), hab)));
      const __m256d g2 = _mm256_mul_pd(_mm256_mul_pd(_mm256_xor_pd(dx, sign), dy), hab);
      const __m256d length = _mm256_sub_pd(t_out, t_in);
      const __m256d linear =
          _mm256_cmp_pd(_mm256_mul_pd(avx2::abs(g2), length),
                        _mm256_mul_pd(_mm256_set1_pd(1e-12), avx2::abs(g1)), _CMP_LE_OQ);
      const __m256d s_linear = _mm256_blendv_pd(inf, _mm256_div_pd(_mm256_xor_pd(g0, sign), g1),
                                                _mm256_cmp_pd(g1, zero, _CMP_LT_OQ));
      const __m256d disc = _mm256_sub_pd(_mm256_mul_pd(g1, g1),
                                         _mm256_mul_pd(_mm256_mul_pd(_mm256_set1_pd(4.0), g2), g0));
      const __m256d root_disc =
          _mm256_or_pd(avx2::abs(_mm256_sqrt_pd(disc)), _mm256_and_pd(sign, g1));  // copysign
      const __m256d q = _mm256_mul_pd(_mm256_set1_pd(-0.5), _mm256_add_pd(g1, root_disc));
      __m256d s_quadratic = inf;
      for (const __m256d root : {_mm256_div_pd(q, g2), _mm256_div_pd(g0, q)}) {
        const __m256d nearer = _mm256_and_pd(_mm256_cmp_pd(root, zero, _CMP_GE_OQ),
                                             _mm256_cmp_pd(root, s_quadratic, _CMP_LT_OQ));
        s_quadratic = _mm256_blendv_pd(s_quadratic, root, nearer);
      }
      s_quadratic = _mm256_blendv_pd(inf, s_quadratic, _mm256_cmp_pd(disc, zero, _CMP_GE_OQ));
      const __m256d s = _mm256_blendv_pd(s_quadratic, s_linear, linear);
      const __m256d at_top = _mm256_and_pd(meets, _mm256_cmp_pd(g0, zero, _CMP_LE_OQ));
      const __m256d hit =
          _mm256_andnot_pd(at_top, _mm256_and_pd(meets, _mm256_cmp_pd(s, length, _CMP_LE_OQ)));
      result = _mm256_blendv_pd(result, t_in, at_top);
      result = _mm256_blendv_pd(result, _mm256_min_pd(t_out, _mm256_add_pd(t_in, s)), hit);
      open = _mm256_andnot_pd(_mm256_or_pd(at_top, hit), open);
    }
    const __m256d ground = _mm256_and_pd(open, _mm256_cmp_pd(t_out, t_bottom, _CMP_GE_OQ));
    result = _mm256_blendv_pd(result, t_bottom, ground);
    open = _mm256_andnot_pd(ground, open);
    if (_mm256_movemask_pd(open) == 0) break;
    t_in = t_out;
    const __m256d along_x = _mm256_cmp_pd(t_next_x, t_next_y, _CMP_LT_OQ);
    // Blends, not masked additions: a t_next of -0 plus 0 would become +0.
    ix = _mm256_blendv_pd(ix, _mm256_add_pd(ix, step_x), along_x);
    t_next_x = _mm256_blendv_pd(t_next_x, _mm256_add_pd(t_next_x, t_cell_x), along_x);
    iy = _mm256_blendv_pd(_mm256_add_pd(iy, step_y), iy, along_x);
    t_next_y = _mm256_blendv_pd(_mm256_add_pd(t_next_y, t_cell_y), t_next_y, along_x);
  }
  _mm256_storeu_pd(t, result);
}

// An entry from code built for any x86-64: no AVX type crosses it.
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
  if (mode_ == ReliefIntersection::kExact) {
    for (int l = 0; l < heights_.levelCount(); ++l) {
      const MipTexture::LevelTexels level = heights_.levelTexels(l);
      const int size = level.mask + 1;
      cv::Mat4f& cells = cells_.emplace_back(size, size);
      float& highest = highest_m_.emplace_back(0.0f);
      for (int r0 = 0; r0 < size; ++r0) {
        const float* row0 = level.texels + static_cast<ptrdiff_t>(r0) * level.row_stride;
        const float* row1 =
            level.texels + static_cast<ptrdiff_t>((r0 + 1) & level.mask) * level.row_stride;
        for (int c0 = 0; c0 < size; ++c0) {
          const int c1 = (c0 + 1) & level.mask;
          cells(r0, c0) = cv::Vec4f(row0[c0], row0[c1], row1[c0], row1[c1]);
          highest = std::max(highest, row0[c0]);
        }
      }
    }
  }
#ifdef HVIO_SIM_AVX2
  four_lanes_ = avx2::cpuHasAvx2() && avx2::gathersReach(heights_);
#endif
}

bool Heightfield::plan(const Vec3& o_w, const Vec3& d_w, double footprint_per_m,
                       March* march) const {
  // planFourRays does this arithmetic in four lanes: change both together.
  if (d_w.z() > kMaxDownZ || o_w.z() <= 0.0) return false;
  const double down = -d_w.z();
  march->t_top = std::max(0.0, (o_w.z() - max_height_m_) / down);
  march->t_bottom = o_w.z() / down;
  // Level of detail from the range at the top of the slab; steps of 2 max(footprint, level-0
  // texel), one to two texels of that level. They jump over blades narrower than a step: 4-13 %
  // of a hovering camera's rays meet the grass more than 1 cm too far (lib/sim/README.md,
  // Speed).
  const double fp = std::max(footprint_per_m * march->t_top, kMinFootprintM);
  march->level = heights_.coarserLevel(fp);
  const double step_xy = 2.0 * std::max(fp, heights_.texelSize());
  const double horizontal =
      (march->t_bottom - march->t_top) * std::sqrt(d_w.x() * d_w.x() + d_w.y() * d_w.y());
  march->steps = static_cast<int>(std::clamp(std::ceil(horizontal / step_xy), 1.0, kMaxSteps));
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
  // cell the ray passes over inside the slab below the level's highest texel: its cost grows
  // with the ray's horizontal run there (up to 0.2 m / tan(elevation) over the level's texel),
  // unbounded towards the horizon.
  // firstCrossingFourRays does this arithmetic in four lanes: change both together.
  const MipTexture::LevelTexels level = heights_.levelTexels(march.level);
  const cv::Mat4f& cells = cells_[march.level];
  const CellFrame frame(heights_, level, o_w);
  const MipTexture::Placement& place = frame.place;
  const double x0 = frame.x0, y0 = frame.y0;
  const double dx = (place.cos * d_w.x() + place.sin * d_w.y()) * frame.per_m;
  const double dy = (-place.sin * d_w.x() + place.cos * d_w.y()) * frame.per_m;
  const double inf = std::numeric_limits<double>::infinity();
  // The ray is above the level's highest texel, and so above every cell, until t_start.
  const double t_start = std::max(march.t_top, (o_w.z() - highest_m_[march.level]) / -d_w.z());
  int64_t ix = detail::floorToInt(x0 + t_start * dx);
  int64_t iy = detail::floorToInt(y0 + t_start * dy);
  // Ranges at which the track enters the next column and the next row of cells.
  const int step_x = dx > 0.0 ? 1 : -1, step_y = dy > 0.0 ? 1 : -1;
  double t_next_x = dx != 0.0 ? (static_cast<double>(ix + (dx > 0.0)) - x0) / dx : inf;
  double t_next_y = dy != 0.0 ? (static_cast<double>(iy + (dy > 0.0)) - y0) / dy : inf;
  const double t_cell_x = dx != 0.0 ? std::abs(1.0 / dx) : inf;
  const double t_cell_y = dy != 0.0 ? std::abs(1.0 / dy) : inf;
  for (double t_in = t_start;;) {
    const double t_out = std::min({t_next_x, t_next_y, march.t_bottom});
    const cv::Vec4f& corners =
        cells(static_cast<int>(iy & level.mask), static_cast<int>(ix & level.mask));
    const double h00 = corners[0], h10 = corners[1], h01 = corners[2], h11 = corners[3];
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

double Heightfield::cast(const March& march, const Vec3& o_w, const Vec3& d_w) const {
  return mode_ == ReliefIntersection::kExact ? firstCrossing(march, o_w, d_w)
                                             : this->march(march, o_w, d_w);
}

bool Heightfield::intersect(const Vec3& o_w, const Vec3& d_w, double footprint_per_m,
                            double* t) const {
  March m{};
  if (!plan(o_w, d_w, footprint_per_m, &m)) return false;
  *t = cast(m, o_w, d_w);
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
      planFourRays(heights_, max_height_m_, o_w, d_w + i, footprint_per_m + i, marches, planned);
      const bool together = planned[0] && planned[1] && planned[2] && planned[3] &&
                            marches[1].level == marches[0].level &&
                            marches[2].level == marches[0].level &&
                            marches[3].level == marches[0].level;
      if (together) {
        if (mode_ == ReliefIntersection::kExact) {
          firstCrossingFourRays(heights_, cells_[marches[0].level], highest_m_[marches[0].level],
                                marches, o_w, d_w + i, t + i);
        } else {
          marchFourRays(heights_, marches, o_w, d_w + i, t + i);
        }
        in_fours += 4;
        continue;
      }
      for (size_t k = 0; k < 4; ++k)
        t[i + k] = planned[k] ? cast(marches[k], o_w, d_w[i + k]) : -1.0;
    }
  }
#endif
  for (; i < n; ++i) {
    if (!intersect(o_w, d_w[i], footprint_per_m[i], &t[i])) t[i] = -1.0;
  }
  return in_fours;
}

}  // namespace hvio::sim
