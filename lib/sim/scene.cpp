#include "sim/scene.h"

#include <algorithm>
#include <cmath>

#include "sim/heightfield.h"

namespace hvio::sim {
namespace {

// Coverage of the inside of an edge at signed distance d (positive inside) by a box filter of
// width w: the fraction of the footprint on the inside.
double edgeCoverage(double d, double w) { return std::clamp(0.5 + d / w, 0.0, 1.0); }

// tanh(2 x) through one exp (glibc's tanh goes through expm1, three times the cost; the
// lawn calls it for every sample); within a few 1e-16 of std::tanh.
double tanhOf2x(double x) {
  const double e = std::exp(-4.0 * std::abs(x));
  return std::copysign((1.0 - e) / (1.0 + e), x);
}

double boxCoverage(double x, double y, double cx, double cy, double half_x, double half_y,
                   double w) {
  return edgeCoverage(half_x - std::abs(x - cx), w) * edgeCoverage(half_y - std::abs(y - cy), w);
}

// Texture layers shared by all scenes: coarse patches (0.12 m texels, 246 m period), mid-scale
// stains (1.6 cm) and fine grain (0.5 mm: finer than the defocus blur of the resting camera).
// One periodic texture per scale would repeat visibly: a fine grain of 1 m period spans the
// 1.6-16 m image of a 1-10 m hover up to 16 times. So the mid and fine scales are each two
// textures of incommensurate texel sizes (ratio 1.3247, the plastic number) and rotations,
// mixed as cos(phi) a + sin(phi) b with a phase phi that varies on the scale of the period
// of a (mid: the coarse layer, fine: the mixed mid layer). The mix keeps the variance and the
// spectrum of a single layer, but a patch and its copy one period of a away see unrelated
// phases: the sum does not repeat within the coarse period.
struct Layers {
  struct Values {
    double coarse, mid, fine;
  };
  MipTexture coarse, mid_a, mid_b, fine_a, fine_b;
  Layers(const SceneParams& params, uint64_t seed, double fine_min_wavelength,
         double fine_max_wavelength) {
    const int n = params.texture_size;
    coarse = MipTexture(spectralNoise(n, seed + 1, 3.0, n / 4.0, 0.8), 0.12, 0.31, Vec2(17, 5));
    mid_a = MipTexture(spectralNoise(n, seed + 2, 2.0, 64.0, 0.6), 0.016, -0.57, Vec2(3.1, 7.7));
    mid_b = MipTexture(spectralNoise(n, seed + 5, 2.0, 64.0, 0.6), 0.016 * kPlastic, 0.93,
                       Vec2(11.3, 2.9));
    fine_a = MipTexture(spectralNoise(n, seed + 3, fine_min_wavelength, fine_max_wavelength, 0.5),
                        0.0005, 1.13, Vec2(0.37, 0.81));
    fine_b = MipTexture(spectralNoise(n, seed + 6, fine_min_wavelength, fine_max_wavelength, 0.5),
                        0.0005 * kPlastic, -0.21, Vec2(0.59, 0.23));
  }

  Values sample(double x, double y, double log2_footprint_m) const {
    Values v;
    v.coarse = coarse.sampleLog2(x, y, log2_footprint_m);
    v.mid = mix(mid_a, mid_b, v.coarse, x, y, log2_footprint_m);
    v.fine = mix(fine_a, fine_b, v.mid, x, y, log2_footprint_m);
    return v;
  }

 private:
  static constexpr double kPlastic = 1.324717957244746;

  // cos(phi) a + sin(phi) b with phi = 2 atan(1.6 m) for the unit-variance modulator m, in the
  // rational form (no trigonometry: rendering calls this twice per sample). The scale 1.6
  // makes the weight of a average zero over m ~ N(0, 1) (that of b is odd in m), so where the
  // modulator has decorrelated, one period of a or b away, the weights are uncorrelated.
  static double mix(const MipTexture& a, const MipTexture& b, double modulator, double x, double y,
                    double log2_footprint_m) {
    const double t = 1.6 * modulator, inv = 1.0 / (1.0 + t * t);
    return (1.0 - t * t) * inv * a.sampleLog2(x, y, log2_footprint_m) +
           2.0 * t * inv * b.sampleLog2(x, y, log2_footprint_m);
  }
};

class HelipadScene : public Scene {
 public:
  HelipadScene(const SceneParams& params, uint64_t seed) : layers_(params, seed, 2.0, 96.0) {}

  double albedo(double x, double y, double fp) const override {
    const Layers::Values t = layers_.sample(x, y, std::log2(fp));
    // Smooth concrete apron: little contrast at any scale (the paper's textureless area).
    const double concrete = 0.55 + 0.015 * t.coarse + 0.012 * t.mid + 0.02 * t.fine;
    const double field = 0.32 + 0.10 * t.coarse + 0.07 * t.mid + 0.06 * t.fine;
    const double on_apron = edgeCoverage(kApronHalfM - std::max(std::abs(x), std::abs(y)), fp);
    double value = field + on_apron * (concrete - field);
    if (on_apron > 0.0) {
      const double paint = paintCoverage(x, y, fp);
      value += paint * (0.82 * (1.0 + 0.03 * t.fine) - value);
    }
    return withTargets(x, y, fp, value);
  }

 private:
  static constexpr double kApronHalfM = 20.0;

  static double paintCoverage(double x, double y, double w) {
    // "H" (bars 0.4 m wide, 3 m tall) inside a ring of radius 3.5 m, the apron border, a
    // taxi line to the south; each shape is evaluated only within its bounding box.
    const double ax = std::abs(x), ay = std::abs(y);
    double c = 0.0;
    if (ax < 3.65 + w && ay < 3.65 + w) {
      c = std::max(boxCoverage(ax, y, 0.75, 0.0, 0.2, 1.5, w),
                   boxCoverage(x, y, 0.0, 0.0, 0.55, 0.2, w));
      c = std::max(c, edgeCoverage(0.15 - std::abs(std::sqrt(x * x + y * y) - 3.5), w));
    }
    const double r_square = std::max(ax, ay);
    if (r_square > 19.4 - w) c = std::max(c, edgeCoverage(0.1 - std::abs(r_square - 19.5), w));
    if (ax < 0.075 + w && y < -3.9 + w)
      c = std::max(c, boxCoverage(x, y, 0.0, -11.6, 0.075, 7.6, w));
    return c;
  }

  Layers layers_;
};

class AsphaltScene : public Scene {
 public:
  AsphaltScene(const SceneParams& params, uint64_t seed) : layers_(params, seed, 2.0, 16.0) {}

  double albedo(double x, double y, double fp) const override {
    // Sand and aggregate stones (1-8 mm) in dark binder, patches and repairs at larger scales.
    const Layers::Values t = layers_.sample(x, y, std::log2(fp));
    const double value = 0.28 + 0.05 * t.coarse + 0.035 * t.mid + 0.08 * t.fine;
    // Dashed centre line along north at x = 1.5 m: 3 m dashes every 6 m.
    const double dash_y = y - 6.0 * std::floor(y / 6.0);
    const double line = edgeCoverage(0.075 - std::abs(x - 1.5), fp) *
                        edgeCoverage(1.5 - std::abs(dash_y - 1.5), fp);
    return withTargets(x, y, fp, value + line * (0.8 - value));
  }

 private:
  Layers layers_;
};

class LawnScene : public Scene {
 public:
  LawnScene(const SceneParams& params, uint64_t seed)
      : layers_(params, seed, 2.0, 48.0),
        relief_(lawnRelief(params.texture_size, seed), kLawnMaxHeightM, params.lawn_intersection) {}

  bool intersect(const Vec3& o_w, const Vec3& d_w, double footprint_per_m,
                 double* t) const override {
    return relief_.intersect(o_w, d_w, footprint_per_m, t);
  }
  void intersectAll(const Vec3& o_w, const Vec3* d_w, const double* footprint_per_m, size_t n,
                    double* t) const override {
    relief_.intersectAll(o_w, d_w, footprint_per_m, n, t);
  }

  double albedo(double x, double y, double fp) const override {
    const double lfp = std::log2(fp);
    const double h = relief_.height(x, y, lfp);
    // Lit blade tips are brighter than the shaded ground between them.
    const Layers::Values t = layers_.sample(x, y, lfp);
    const double value = 0.3 + 0.05 * t.coarse + 0.05 * t.mid + 0.09 * tanhOf2x(t.fine) +
                         0.6 * (h - kLawnMeanHeightM);
    return withTargets(x, y, fp, value);
  }

  double supportHeight() const override { return 0.14; }

 private:
  Layers layers_;
  Heightfield relief_;
};

}  // namespace

MipTexture lawnRelief(int texture_size, uint64_t seed) {
  cv::Mat1f heights = spectralNoise(texture_size, seed + 4, 3.0, 60.0, 0.7);
  for (float& h : heights) {
    h = static_cast<float>(std::clamp(kLawnMeanHeightM + 0.045 * h, 0.0, kLawnMaxHeightM));
  }
  return MipTexture(heights, 0.004, 0.77, Vec2(0.11, 0.53));
}

std::unique_ptr<Scene> Scene::create(SceneType type, const SceneParams& params, uint64_t seed) {
  std::unique_ptr<Scene> scene;
  switch (type) {
    case SceneType::kHelipad:
      scene = std::make_unique<HelipadScene>(params, seed);
      break;
    case SceneType::kAsphalt:
      scene = std::make_unique<AsphaltScene>(params, seed);
      break;
    case SceneType::kLawn:
      scene = std::make_unique<LawnScene>(params, seed);
      break;
  }
  // Surveying targets around the take-off point; their centres are exact saddle corners.
  scene->targets_ = {{Vec2(2.0, -1.8), 0.6},
                     {Vec2(-2.2, 2.0), 0.6},
                     {Vec2(8.0, 6.0), 0.8},
                     {Vec2(-9.0, -7.0), 0.8},
                     {Vec2(12.0, -10.0), 0.8}};
  return scene;
}

bool Scene::intersect(const Vec3& o_w, const Vec3& d_w, double /*footprint_per_m*/,
                      double* t) const {
  if (d_w.z() > -1e-9 || o_w.z() <= 0.0) return false;
  *t = o_w.z() / -d_w.z();
  return true;
}

void Scene::intersectAll(const Vec3& o_w, const Vec3* d_w, const double* footprint_per_m, size_t n,
                         double* t) const {
  for (size_t i = 0; i < n; ++i) {
    if (!intersect(o_w, d_w[i], footprint_per_m[i], &t[i])) t[i] = -1.0;
  }
}

double Scene::withTargets(double x, double y, double w, double ground) const {
  for (const GroundTarget& target : targets_) {
    const double dx = x - target.center_w_m.x(), dy = y - target.center_w_m.y();
    const double half = 0.5 * target.size_m;
    if (std::abs(dx) > half + w || std::abs(dy) > half + w) continue;
    // The box-filtered sign pattern is separable, so the filtered saddle stays centred.
    const double sx = std::clamp(2.0 * dx / w, -1.0, 1.0);
    const double sy = std::clamp(2.0 * dy / w, -1.0, 1.0);
    const double reflectance = 0.08 + 0.8 * (0.5 + 0.5 * sx * sy);
    return ground + boxCoverage(dx, dy, 0.0, 0.0, half, half, w) * (reflectance - ground);
  }
  return ground;
}

}  // namespace hvio::sim
