// The ground the rig flies over: albedo (reflectance in [0, 1]) and geometry. helipad and
// asphalt are the plane z = 0; lawn is a heightfield 0 <= z <= kLawnMaxHeightM ray-cast as
// real geometry, so a homography is only approximately valid over it (paper IV.D).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/types.h"
#include "sim/heightfield.h"
#include "sim/texture.h"

namespace hvio::sim {

enum class SceneType { kHelipad, kAsphalt, kLawn };

constexpr double kLawnMaxHeightM = 0.2;
constexpr double kLawnMeanHeightM = 0.09;

// The lawn's grass relief for a scene seed: 4 mm texels, clumps of 1.2-24 cm, heights
// kLawnMeanHeightM +- 0.045 m clipped to [0, kLawnMaxHeightM].
MipTexture lawnRelief(int texture_size, uint64_t seed);

// A square ground control target split into four quadrants (dark top-left/bottom-right):
// its centre is a saddle corner whose world position is known exactly.
struct GroundTarget {
  Vec2 center_w_m = Vec2::Zero();
  double size_m = 0.6;
};

struct SceneParams {
  int texture_size = 2048;  // texels per side of each texture layer (power of two)
  // How rays meet the lawn's relief (lawn.intersection): exact steps over no blade; the march,
  // the default before 2026-12-17, misses thin blades (lib/sim/README.md, Speed).
  ReliefIntersection lawn_intersection = ReliefIntersection::kExact;
};

class Scene {
 public:
  static std::unique_ptr<Scene> create(SceneType type, const SceneParams& params, uint64_t seed);
  virtual ~Scene() = default;

  // First intersection of the ray o + t d (d unit, pointing down) with the ground; false if
  // the ray misses. footprint_per_m: pixel footprint per metre of range (for the heightfield's
  // level of detail).
  virtual bool intersect(const Vec3& o_w, const Vec3& d_w, double footprint_per_m, double* t) const;
  // intersect() for n rays from one origin (a row of pixels): t[i] is negative where ray i
  // misses, else what intersect() gives.
  virtual void intersectAll(const Vec3& o_w, const Vec3* d_w, const double* footprint_per_m,
                            size_t n, double* t) const;
  // Mean reflectance over a footprint of side footprint_m around the ground point (x, y).
  virtual double albedo(double x_m, double y_m, double footprint_m) const = 0;
  // Highest ground point: where a resting rig's landing gear stands.
  virtual double supportHeight() const { return 0.0; }
  const std::vector<GroundTarget>& targets() const { return targets_; }

 protected:
  // The albedo `ground` at (x, y) with the ground targets painted over it.
  double withTargets(double x_m, double y_m, double footprint_m, double ground) const;

  std::vector<GroundTarget> targets_;
};

}  // namespace hvio::sim
