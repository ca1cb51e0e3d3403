// Geometry of a heightfield ground: heights 0 <= z <= max_height_m from a mip-mapped periodic
// texture, intersected by marching each ray through that slab at a level of detail set by
// the pixel footprint, then refining the bracketed hit by regula falsi.
#pragma once

#include <cstddef>
#include <utility>

#include "core/types.h"
#include "sim/texture.h"

namespace hvio::sim {

class Heightfield {
 public:
  Heightfield(MipTexture heights, double max_height_m)
      : heights_(std::move(heights)), max_height_m_(max_height_m) {}

  // First intersection of the ray o + t d (d unit, pointing down); false if the ray points up
  // or starts below the ground. footprint_per_m: pixel footprint per metre of range.
  bool intersect(const Vec3& o_w, const Vec3& d_w, double footprint_per_m, double* t) const;
  // The same for n rays from one origin: t[i] is negative where ray i misses. Four rays are
  // marched at once where the CPU has AVX2; every t is the same as the single ray's.
  void intersect(const Vec3& o_w, const Vec3* d_w, const double* footprint_per_m, size_t n,
                 double* t) const;
  // Height at (x, y) averaged over the footprint (trilinear).
  float height(double x_m, double y_m, double log2_footprint_m) const {
    return heights_.sampleLog2(x_m, y_m, log2_footprint_m);
  }
  // Whether intersect() over several rays uses the four-ray march on this CPU.
  static bool marchesFourRaysAtOnce();

  // One ray's march: samples at t_top + i dt for i = 0..steps (t_top + steps dt = t_bottom,
  // where the ray meets z = 0) in the heights' mip level `level`.
  struct March {
    double t_top, t_bottom, dt;
    int steps, level;
  };

 private:
  bool plan(const Vec3& o_w, const Vec3& d_w, double footprint_per_m, March* march) const;
  double march(const March& march, const Vec3& o_w, const Vec3& d_w) const;

  MipTexture heights_;
  double max_height_m_;
};

}  // namespace hvio::sim
