// Geometry of a heightfield ground: heights 0 <= z <= max_height_m from a mip-mapped periodic
// texture, the bilinear surface of the mip level the pixel footprint sets. A ray meets it
// exactly, cell by cell, or by marching through that slab and refining the bracketed hit by
// regula falsi (it steps over blades narrower than a step).
#pragma once

#include <cstddef>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "core/types.h"
#include "sim/texture.h"

namespace hvio::sim {

// How a ray meets the surface: kExact, the first crossing of the ray with the bilinear patch
// of each texel cell it passes over, in order (a quadratic per cell; as many cells as the ray's
// run through the slab holds, so rays near the horizon are slow); kMarch, steps of one to two
// texels then regula falsi (4-13 % of a hovering camera's rays land more than 1 cm behind the
// first crossing, lib/sim/README.md, Speed).
enum class ReliefIntersection { kMarch, kExact };

class Heightfield {
 public:
  // Throws std::invalid_argument if `heights` has no texels.
  Heightfield(MipTexture heights, double max_height_m, ReliefIntersection mode);

  // First intersection of the ray o + t d (d unit, pointing down); false if the ray points up
  // or starts below the ground. footprint_per_m: pixel footprint per metre of range.
  bool intersect(const Vec3& o_w, const Vec3& d_w, double footprint_per_m, double* t) const;
  // intersect() for n rays from one origin: t[i] is negative where ray i misses, else bit for
  // bit the single ray's. Where castsFourRaysAtOnce(), groups of four neighbouring rays that
  // all meet the slab and read the same mip level are cast at once in AVX2 lanes; returns how
  // many rays were.
  size_t intersectAll(const Vec3& o_w, const Vec3* d_w, const double* footprint_per_m, size_t n,
                      double* t) const;
  // Height at (x, y) averaged over the footprint (trilinear).
  float height(double x_m, double y_m, double log2_footprint_m) const {
    return heights_.sampleLog2(x_m, y_m, log2_footprint_m);
  }
  // On an x86-64 build by GCC or Clang on a CPU with AVX2, for heights whose texel indices fit
  // the gathers' int32.
  bool castsFourRaysAtOnce() const { return four_lanes_; }

  // One ray's march: the heights of mip level `level` sampled at t_top + i dt for
  // i = 0..steps (dt = (t_bottom - t_top) / steps; the ray meets z = 0 at t_bottom). kExact
  // walks the cells of the same level, from where the ray comes down to the level's highest
  // texel (t_top at the earliest) to t_bottom.
  struct March {
    double t_top, t_bottom, dt;
    int steps, level;
  };
  // The march of intersect(); false where intersect() is.
  bool plan(const Vec3& o_w, const Vec3& d_w, double footprint_per_m, March* march) const;

 private:
  // march() or firstCrossing(), as the mode says.
  double cast(const March& march, const Vec3& o_w, const Vec3& d_w) const;
  double march(const March& march, const Vec3& o_w, const Vec3& d_w) const;
  double firstCrossing(const March& march, const Vec3& o_w, const Vec3& d_w) const;

  MipTexture heights_;
  // kExact: per level, the corner heights of each cell side by side, (h00, h10, h01, h11) of
  // the cell whose first corner is texel (c, r) at (r, c), wrapped. A walk reads a cell in one
  // load instead of four scattered ones, at four times the heights' memory (85 MB for
  // the lawn's 2048^2 texels).
  std::vector<cv::Mat4f> cells_;
  // kExact: the highest texel of each level, at least 0, so that a walk starting where the ray
  // comes down to it starts before the ground.
  std::vector<float> highest_m_;
  double max_height_m_;
  ReliefIntersection mode_;
  bool four_lanes_;
};

}  // namespace hvio::sim
