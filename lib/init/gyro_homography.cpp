#include "init/gyro_homography.h"

#include <cmath>

#include <Eigen/Eigenvalues>

#include "core/lie.h"

namespace hvio::init {
namespace {

using Mat5 = Eigen::Matrix<double, 5, 5>;
using Vec5 = Eigen::Matrix<double, 5, 1>;
using Mat25 = Eigen::Matrix<double, 2, 5>;
using Mat32 = Eigen::Matrix<double, 3, 2>;

// Two unit vectors orthogonal to the unit n and to each other: the normal's update directions.
Mat32 tangentBasis(const Vec3& n) {
  const Vec3 a = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 b1 = (a - a.dot(n) * n).normalized();
  Mat32 B;
  B << b1, n.cross(b1);
  return B;
}

// Eq. 3 with n fixed is linear in u = t / d: [p_j]x (R p_i + u n^T p_i) = 0 (the algebraic form
// of eq. 2), solved in the least-squares sense as Gauss-Newton's start.
Vec3 translationGivenNormal(const std::vector<Vec2>& xy_i, const std::vector<Vec2>& xy_j,
                            const Mat3& R_cj_ci, const Vec3& n) {
  Mat3 A = Mat3::Zero();
  Vec3 b = Vec3::Zero();
  for (size_t k = 0; k < xy_i.size(); ++k) {
    const Vec3 p_i(xy_i[k].x(), xy_i[k].y(), 1.0);
    const Mat3 S = hat(Vec3(xy_j[k].x(), xy_j[k].y(), 1.0));
    const double s = n.dot(p_i);
    A += s * s * S.transpose() * S;
    b -= s * S.transpose() * S * (R_cj_ci * p_i);
  }
  return A.ldlt().solve(b);
}

}  // namespace

std::optional<PlaneMotion> estimatePlaneMotionGivenRotation(const std::vector<Vec2>& xy_i,
                                                            const std::vector<Vec2>& xy_j,
                                                            const Mat3& R_cj_ci,
                                                            const Vec3& n_prior_ci, bool fix_normal,
                                                            std::string* failure) {
  if (xy_i.size() < 3) {
    *failure =
        "gyro-aided homography: only " + std::to_string(xy_i.size()) + " correspondences (need 3)";
    return std::nullopt;
  }
  PlaneMotion m;
  m.R_cj_ci = R_cj_ci;
  m.n_ci = n_prior_ci.normalized();
  m.t_over_d = translationGivenNormal(xy_i, xy_j, R_cj_ci, m.n_ci);
  // Unknowns u (3) and, unless fixed, the normal's tangent step (2). The transfer error is
  // zero at the solution of exact data, so Gauss-Newton converges quadratically from the
  // prior's start; 20 iterations are a safeguard, not a budget.
  const int unknowns = fix_normal ? 3 : 5;
  constexpr int kMaxIterations = 20;
  bool converged = false;
  for (int iteration = 0;; ++iteration) {
    const Mat32 B = tangentBasis(m.n_ci);
    Mat5 JtJ = Mat5::Zero();
    Vec5 Jtr = Vec5::Zero();
    for (size_t k = 0; k < xy_i.size(); ++k) {
      const Vec3 p_i(xy_i[k].x(), xy_i[k].y(), 1.0);
      // Depth along p_i in camera i is d / (n^T p_i), in camera j that times h_z.
      const double s = m.n_ci.dot(p_i);
      const Vec3 h = R_cj_ci * p_i + m.t_over_d * s;
      if (!(s > 0.0 && h.z() > 0.0)) {
        *failure = "gyro-aided homography: correspondence " + std::to_string(k) + " of " +
                   std::to_string(xy_i.size()) + " is behind a camera";
        return std::nullopt;
      }
      Eigen::Matrix<double, 2, 3> P;  // derivative of the projection h -> h_xy / h_z
      P << 1.0 / h.z(), 0.0, -h.x() / (h.z() * h.z()), 0.0, 1.0 / h.z(), -h.y() / (h.z() * h.z());
      Mat25 J;
      J.leftCols<3>() = s * P;
      J.rightCols<2>() = P * m.t_over_d * (p_i.transpose() * B);
      const Vec2 r = xy_j[k] - h.head<2>() / h.z();  // eq. 21
      JtJ += J.transpose() * J;
      Jtr += J.transpose() * r;
    }
    if (converged || iteration == kMaxIterations) break;
    const auto A = JtJ.topLeftCorner(unknowns, unknowns);
    if (!fix_normal) {
      // Without translation the normal does not change the image (its block is ~|u|^2):
      // unobservable, not degenerate data to fit.
      const Eigen::SelfAdjointEigenSolver<Mat5> eigen(JtJ, Eigen::EigenvaluesOnly);
      if (!(eigen.eigenvalues()(0) > 1e-12 * eigen.eigenvalues()(4))) {
        *failure =
            "gyro-aided homography: translation |t|/d = " + std::to_string(m.t_over_d.norm()) +
            " too small to observe the plane normal";
        return std::nullopt;
      }
    }
    const Eigen::VectorXd step = A.ldlt().solve(Jtr.head(unknowns));
    m.t_over_d += step.head<3>();
    if (!fix_normal) m.n_ci = (m.n_ci + B * step.tail<2>()).normalized();
    // Quadratic convergence: after a step of 1e-12 (against |u| ~ 0.1, |n| = 1) the next is at
    // rounding level.
    converged = step.norm() < 1e-12;
  }
  return m;
}

}  // namespace hvio::init
