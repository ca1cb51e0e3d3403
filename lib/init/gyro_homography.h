// Plane motion between two keyframes given their rotation (hvio's refinement of paper III.B-C,
// estimator.init.homography_rotation: gyro): with R_cj_ci from the gyro pre-integration, eq. 3
// leaves H - R = (t / d) n^T, whose translation over plane distance and normal are fitted to
// the correspondences directly. Unlike the decomposition of H this stays well-posed when the
// camera moves along the plane normal (a vertical climb); lib/init/README.md has the algebra.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "init/homography.h"

namespace hvio::init {

// t_over_d and n_ci (PlaneMotion's convention) with R_cj_ci given, minimizing the eq. 21
// transfer error ||p_j - pi((R + t_over_d n^T) p_i)|| of the correspondences xy_i[k] <-> xy_j[k]
// (normalized coordinates, inliers only) by Gauss-Newton, started from the prior normal
// n_prior_ci with the translation linear in it. fix_normal: n_ci = n_prior_ci, only t_over_d is
// fitted. nullopt with *failure set when there are fewer than 3 correspondences, the normal is
// unobservable (no translation) or a point is behind either camera.
std::optional<PlaneMotion> estimatePlaneMotionGivenRotation(const std::vector<Vec2>& xy_i,
                                                            const std::vector<Vec2>& xy_j,
                                                            const Mat3& R_cj_ci,
                                                            const Vec3& n_prior_ci, bool fix_normal,
                                                            std::string* failure);

}  // namespace hvio::init
