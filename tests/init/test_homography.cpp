// Homography estimation and the normal-based choice of its decomposition (paper eq. 2-5, 21)
// on the synthetic take-off; the gyro-aided plane motion (gyro_homography.h) on two views of a
// plane, beside the decomposition where the latter is degenerate (motion along the normal).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include <Eigen/Eigenvalues>

#include "init/geometry.h"
#include "init/gyro_homography.h"
#include "init/homography.h"
#include "synthetic_window.h"

namespace hvio::init {
namespace {

struct Pair {
  std::vector<Vec2> xy_i;
  std::vector<Vec2> xy_j;
  Mat3 R_cj_ci;
  Vec3 t_cj_ci;
  Vec3 n_ci;  // true plane normal in camera i, pointing to the ground
  double d_i;
  Vec3 n_prior_ci;  // from the (perturbed) IMU-only attitude
};

Pair makePair(const test::SyntheticWindow& s, size_t i) {
  Pair p;
  for (const auto& [a, b] : commonFeatures(s.window[i].features, s.window[i + 1].features)) {
    p.xy_i.push_back(a->xy);
    p.xy_j.push_back(b->xy);
  }
  const SE3& T_b_c = s.calib.cam0.T_b_c;
  const SE3 T_w_ci = SE3(s.truth[i].q_w_b, s.truth[i].p_w_b) * T_b_c;
  const SE3 T_w_cj = SE3(s.truth[i + 1].q_w_b, s.truth[i + 1].p_w_b) * T_b_c;
  const SE3 T_cj_ci = T_w_cj.inverse() * T_w_ci;
  p.R_cj_ci = T_cj_ci.rotation();
  p.t_cj_ci = T_cj_ci.translation();
  p.n_ci = T_w_ci.rotation().transpose() * Vec3(0, 0, -1);
  p.d_i = T_w_ci.translation().z();
  const Quat& q_w_b = s.window[i].state.q_w_b;
  p.n_prior_ci = (q_w_b * T_b_c.quat()).conjugate() * Vec3(0, 0, -1);
  return p;
}

double angle(const Mat3& a, const Mat3& b) { return logSO3(a.transpose() * b).norm(); }

TEST(Homography, NoiseFreeRecoversTheRelativeMotion) {
  const test::SyntheticWindow s = test::makeSyntheticWindow({});
  for (size_t i = 0; i + 1 < s.window.size(); ++i) {
    const Pair p = makePair(s, i);
    ASSERT_GT(p.xy_i.size(), 50u);
    std::string failure;
    const auto e = estimateHomography(p.xy_i, p.xy_j, p.n_prior_ci, 1e-3, 30, &failure);
    ASSERT_TRUE(e) << failure;
    EXPECT_EQ(e->inliers.size(), p.xy_i.size());
    ASSERT_EQ(e->indicator.size(), e->inliers.size());
    // Eq. 21 of exact data is what OpenCV's Levenberg-Marquardt refinement leaves when it stops
    // (~1e-9); 1e-7 (4e-5 px) is far below the 1e-3 a wrong model leaves.
    for (double ind : e->indicator) EXPECT_LT(ind, 1e-7);
    // Noise-free: only the double-precision arithmetic of the estimation remains (1e-6 rad/m is
    // a thousand times the sub-micro-radian level of a well-conditioned 8x9 system).
    EXPECT_LT(angle(e->motion().R_cj_ci, p.R_cj_ci), 1e-6) << "pair " << i;
    EXPECT_LT((e->motion().t_over_d * p.d_i - p.t_cj_ci).norm(), 1e-6) << "pair " << i;
    EXPECT_LT((e->motion().n_ci - p.n_ci).norm(), 1e-6) << "pair " << i;
  }
}

TEST(Homography, TheOtherVisibleDecompositionIsRejectedByTheNormal) {
  const test::SyntheticWindow s = test::makeSyntheticWindow({});
  const Pair p = makePair(s, 3);
  std::string failure;
  const auto e = estimateHomography(p.xy_i, p.xy_j, p.n_prior_ci, 1e-3, 30, &failure);
  ASSERT_TRUE(e) << failure;
  ASSERT_EQ(e->solutions.size(), 4u);
  // The positive-depth test leaves two solutions (paper III.C), one of them wrong.
  ASSERT_EQ(e->visible.size(), 2u);
  const int other = e->visible[0] == e->chosen ? e->visible[1] : e->visible[0];
  const PlaneMotion& wrong = e->solutions[static_cast<size_t>(other)];
  std::printf("wrong solution: rotation error %.3f rad, normal error %.3f\n",
              angle(wrong.R_cj_ci, p.R_cj_ci), (wrong.n_ci - p.n_ci).norm());
  // Twice the noisy-case bounds below (1.5e-2 rad, 0.1) or more (measured 0.056 rad, 0.35).
  EXPECT_GT(angle(wrong.R_cj_ci, p.R_cj_ci), 0.03);
  EXPECT_GT((wrong.n_ci - p.n_ci).norm(), 0.2);
  EXPECT_LT((e->motion().n_ci - p.n_ci).norm(), 1e-6);
  // The choice follows the prior: a prior at the wrong normal picks the wrong solution.
  EXPECT_EQ(selectByNormal(e->solutions, e->visible, wrong.n_ci), other);
  EXPECT_EQ(selectByNormal(e->solutions, e->visible, p.n_prior_ci), e->chosen);
}

TEST(Homography, HalfPixelNoise) {
  test::SyntheticOptions o;
  o.noise_px = 0.5;
  const test::SyntheticWindow s = test::makeSyntheticWindow(o);
  const double f = s.calib.cam0.model.fu();
  for (size_t i = 0; i + 1 < s.window.size(); ++i) {
    const Pair p = makePair(s, i);
    std::string failure;
    const auto e = estimateHomography(p.xy_i, p.xy_j, p.n_prior_ci, 2.0 / f, 30, &failure);
    ASSERT_TRUE(e) << failure;
    // 2 px is four sigma of a 0.5 px-per-axis difference (sigma 0.7 px): almost all inliers.
    EXPECT_GT(e->inliers.size(), 0.95 * p.xy_i.size());
    // Bounds from the conditioning: H's entries are fitted to ~1e-3 / sqrt(N / 8) ~ 3e-4 (0.5 px
    // is 1.25e-3 normalized, N ~ 100-230 points), and decomposing H divides that by the motion
    // over depth |t| / d ~ 0.12-0.2 here (a small rotation and a translation along the image
    // plane move the image almost alike): ~2e-3 rad one sigma for the rotation and the normal.
    // Bounds ~7 sigma: 1.5e-2 rad, normal 0.1, and the translation (|t| ~ 0.25-0.4 m) 0.05 m.
    // Measured: at most 7.0e-3 rad, 0.042, 0.017 m over the 9 pairs.
    EXPECT_LT(angle(e->motion().R_cj_ci, p.R_cj_ci), 1.5e-2) << "pair " << i;
    EXPECT_LT((e->motion().t_over_d * p.d_i - p.t_cj_ci).norm(), 0.05) << "pair " << i;
    EXPECT_LT((e->motion().n_ci - p.n_ci).norm(), 0.1) << "pair " << i;
  }
}

TEST(Homography, TooFewFeaturesFail) {
  const test::SyntheticWindow s = test::makeSyntheticWindow({});
  Pair p = makePair(s, 0);
  p.xy_i.resize(20);
  p.xy_j.resize(20);
  std::string failure;
  EXPECT_FALSE(estimateHomography(p.xy_i, p.xy_j, p.n_prior_ci, 1e-3, 30, &failure));
  EXPECT_NE(failure.find("20 common features"), std::string::npos) << failure;
}

// Two views of the plane n_ci^T p_ci = d_i: camera j at p_cj = R_cj_ci p_ci + t_cj_ci, points
// drawn uniformly in camera i's normalized field (|x|, |y| < 0.6, about the simulated camera's
// 77 x 53 deg) and kept if camera j sees them in front and in its field too.
struct PlaneViews {
  std::vector<Vec2> xy_i;
  std::vector<Vec2> xy_j;
  Mat3 R_cj_ci;
  Vec3 t_over_d;
  Vec3 n_ci;
};

PlaneViews makePlaneViews(const Mat3& R_cj_ci, const Vec3& t_cj_ci, const Vec3& n_ci, double d_i,
                          size_t points, double noise_xy, uint64_t seed) {
  PlaneViews v{{}, {}, R_cj_ci, t_cj_ci / d_i, n_ci};
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(-0.6, 0.6);
  std::normal_distribution<double> normal(0.0, noise_xy);
  while (v.xy_i.size() < points) {
    const Vec3 ray(uniform(rng), uniform(rng), 1.0);
    const Vec3 p_ci = d_i / n_ci.dot(ray) * ray;
    const Vec3 p_cj = R_cj_ci * p_ci + t_cj_ci;
    const Vec2 xy_j = p_cj.head<2>() / p_cj.z();
    if (p_cj.z() <= 0.0 || xy_j.cwiseAbs().maxCoeff() > 0.8) continue;
    v.xy_i.push_back(ray.head<2>() + Vec2(normal(rng), normal(rng)));
    v.xy_j.push_back(xy_j + Vec2(normal(rng), normal(rng)));
  }
  return v;
}

// Angle between two unit vectors, radians.
double angleBetween(const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// Camera i 1.2 m above the ground, tilted by ~5 deg (the simulated rig's mounting and roll).
const Vec3 kNormal = Vec3(0.06, -0.07, 1.0).normalized();
constexpr double kDistanceM = 1.2;

// A climb along the normal by step_m (camera centre c_j = -step_m n_ci in camera i):
// t_cj_ci = -R c_j.
Vec3 climbAlongNormal(const Mat3& R_cj_ci, double step_m) { return R_cj_ci * kNormal * step_m; }

TEST(GyroHomography, NoiseFreeRecoversTranslationAndNormalExactly) {
  struct Case {
    const char* name;
    Mat3 R_cj_ci;
    Vec3 t_cj_ci;
  };
  const Mat3 R = expSO3(Vec3(0.03, -0.02, 0.12));
  const std::vector<Case> cases{
      {"oblique climb", R, Vec3(0.08, -0.05, -0.1)},
      {"along the normal, turning", R, climbAlongNormal(R, 0.1)},
      {"along the normal, no rotation", Mat3::Identity(), climbAlongNormal(Mat3::Identity(), 0.1)},
      {"along the normal, descending", R, climbAlongNormal(R, -0.1)}};
  // The prior 5 deg off the truth: the free normal converges to the truth, not to it.
  const Vec3 n_prior = expSO3(Vec3(0.07, -0.05, 0.0)) * kNormal;
  for (const Case& c : cases) {
    const PlaneViews v = makePlaneViews(c.R_cj_ci, c.t_cj_ci, kNormal, kDistanceM, 100, 0.0, 3);
    std::string failure;
    const auto free =
        estimatePlaneMotionGivenRotation(v.xy_i, v.xy_j, v.R_cj_ci, n_prior, false, &failure);
    ASSERT_TRUE(free) << c.name << ": " << failure;
    // Exact data, a zero-residual Gauss-Newton: rounding of the 100-point normal equations
    // (~1e-15 relative) is what remains; 1e-10 bounds it with room.
    EXPECT_LT((free->t_over_d - v.t_over_d).norm(), 1e-10) << c.name;
    EXPECT_LT((free->n_ci - v.n_ci).norm(), 1e-10) << c.name;
    EXPECT_EQ(free->R_cj_ci, v.R_cj_ci) << c.name;
    const auto fixed =
        estimatePlaneMotionGivenRotation(v.xy_i, v.xy_j, v.R_cj_ci, kNormal, true, &failure);
    ASSERT_TRUE(fixed) << c.name << ": " << failure;
    EXPECT_LT((fixed->t_over_d - v.t_over_d).norm(), 1e-10) << c.name;
    EXPECT_EQ(fixed->n_ci, kNormal) << c.name;
    // A fixed wrong normal cannot explain the images: its translation is off.
    const auto wrong =
        estimatePlaneMotionGivenRotation(v.xy_i, v.xy_j, v.R_cj_ci, n_prior, true, &failure);
    ASSERT_TRUE(wrong) << c.name << ": " << failure;
    EXPECT_GT((wrong->t_over_d - v.t_over_d).norm(), 1e-3) << c.name;
  }
}

TEST(GyroHomography, FailsWithoutTranslationOrWithPointsBehind) {
  const Mat3 R = expSO3(Vec3(0.03, -0.02, 0.12));
  const PlaneViews still = makePlaneViews(R, Vec3::Zero(), kNormal, kDistanceM, 100, 0.0, 3);
  std::string failure;
  EXPECT_FALSE(
      estimatePlaneMotionGivenRotation(still.xy_i, still.xy_j, R, kNormal, false, &failure));
  EXPECT_NE(failure.find("too small to observe the plane normal"), std::string::npos) << failure;
  // With the normal fixed, no translation is an ordinary answer.
  const auto fixed =
      estimatePlaneMotionGivenRotation(still.xy_i, still.xy_j, R, kNormal, true, &failure);
  ASSERT_TRUE(fixed) << failure;
  EXPECT_LT(fixed->t_over_d.norm(), 1e-12);
  // A prior normal pointing away from the plane puts every point behind camera i.
  const PlaneViews v =
      makePlaneViews(R, climbAlongNormal(R, 0.1), kNormal, kDistanceM, 100, 0.0, 3);
  EXPECT_FALSE(estimatePlaneMotionGivenRotation(v.xy_i, v.xy_j, R, -kNormal, false, &failure));
  EXPECT_NE(failure.find("behind a camera"), std::string::npos) << failure;
  EXPECT_FALSE(estimatePlaneMotionGivenRotation({v.xy_i[0], v.xy_i[1]}, {v.xy_j[0], v.xy_j[1]}, R,
                                                kNormal, false, &failure));
  EXPECT_NE(failure.find("only 2 correspondences"), std::string::npos) << failure;
}

// Fisher information of the image points in camera j about the unknowns, per unit noise
// variance (one-sided transfer, x_i exact): u = t / d (3), the normal's tangent step (2) and,
// unless the gyro gives it, the rotation (3); by central differences of the projection.
Eigen::MatrixXd transferInformation(const PlaneViews& v, bool rotation_known) {
  const int unknowns = rotation_known ? 5 : 8;
  Eigen::Matrix<double, 3, 2> B;
  B.col(0) = (Vec3::UnitX() - v.n_ci.x() * v.n_ci).normalized();
  B.col(1) = v.n_ci.cross(B.col(0));
  const auto project = [&](const Eigen::VectorXd& x) {
    const Mat3 R = rotation_known ? v.R_cj_ci : Mat3(expSO3(x.tail<3>()) * v.R_cj_ci);
    const Vec3 u = v.t_over_d + x.head<3>();
    const Vec3 n = (v.n_ci + B * x.segment<2>(3)).normalized();
    Eigen::VectorXd xy_j(2 * v.xy_i.size());
    for (size_t k = 0; k < v.xy_i.size(); ++k) {
      const Vec3 p_i(v.xy_i[k].x(), v.xy_i[k].y(), 1.0);
      const Vec3 h = R * p_i + u * n.dot(p_i);
      xy_j.segment<2>(2 * static_cast<Eigen::Index>(k)) = h.head<2>() / h.z();
    }
    return xy_j;
  };
  Eigen::MatrixXd J(2 * v.xy_i.size(), unknowns);
  const double step = 1e-6;
  for (int c = 0; c < unknowns; ++c) {
    const Eigen::VectorXd dx = step * Eigen::VectorXd::Unit(unknowns, c);
    J.col(c) = (project(dx) - project(-dx)) / (2.0 * step);
  }
  return J.transpose() * J;
}

// Smallest over largest eigenvalue: 0 for an unknown the images do not determine.
double conditioning(const Eigen::MatrixXd& information) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(information);
  return eigen.eigenvalues()(0) / eigen.eigenvalues().tail<1>()(0);
}

// The degeneracy itself: along the normal, H = R + u n^T is unchanged to first order by a tilt
// of R with a matching tilt of n and a lateral u (README), so the decomposition's information
// is singular there but not on an oblique climb; with R given it is regular in both.
TEST(GyroHomography, AlongTheNormalOnlyTheDecompositionIsDegenerate) {
  const Mat3 R = expSO3(Vec3(0.01, -0.005, 0.08));
  const PlaneViews climb =
      makePlaneViews(R, climbAlongNormal(R, 0.1), kNormal, kDistanceM, 100, 0.0, 3);
  const PlaneViews oblique =
      makePlaneViews(R, Vec3(0.06, -0.04, -0.08), kNormal, kDistanceM, 100, 0.0, 3);
  const double climb_decomposition = conditioning(transferInformation(climb, false));
  const double climb_gyro = conditioning(transferInformation(climb, true));
  const double oblique_decomposition = conditioning(transferInformation(oblique, false));
  std::printf(
      "information conditioning: along the normal decomposition %.1e, gyro-aided %.1e; oblique "
      "decomposition %.1e\n",
      climb_decomposition, climb_gyro, oblique_decomposition);
  // Central differences of step 1e-6 on a 0.08 m / 1.2 m motion: a true null space shows as
  // ~1e-12 or less, against ~1e-4 for the regular ones.
  EXPECT_LT(climb_decomposition, 1e-9);
  EXPECT_GT(climb_gyro, 1e-6);
  EXPECT_GT(oblique_decomposition, 1e-6);
}

// A climb along the normal with the take-offs' noise (0.3 px, 100 features, a 10 cm keyframe
// step at 1.2 m): the decomposition's rotation is degenerate there (lib/init/README.md), the
// gyro-aided normal and translation are not. The gyro's rotation carries 1e-4 rad of error
// (a 3e-4 rad/s bias error and the noise over a 0.2 s keyframe interval).
TEST(GyroHomography, AlongTheNormalBeatsTheDecomposition) {
  const double focal_px = sim::makeCalibration(sim::SimParams()).cam0.model.fu();
  const Mat3 R = expSO3(Vec3(0.01, -0.005, 0.08));
  const Mat3 R_gyro = R * expSO3(Vec3(7e-5, -7e-5, 0.0));
  const Vec3 n_prior = expSO3(Vec3(0.02, -0.02, 0.0)) * kNormal;  // the IMU-only attitude's error
  constexpr int kTrials = 40;
  double decomposition_rotation = 0.0;  // sums of squares, rad^2
  double decomposition_normal = 0.0;
  double decomposition_translation = 0.0;  // of t / d's direction
  double gyro_normal = 0.0;
  double gyro_translation = 0.0;  // of t / d's direction
  double fixed_translation = 0.0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const PlaneViews v = makePlaneViews(R, climbAlongNormal(R, 0.1), kNormal, kDistanceM, 100,
                                        0.3 / focal_px, 100 + static_cast<uint64_t>(trial));
    std::string failure;
    const auto h = estimateHomography(v.xy_i, v.xy_j, n_prior, 1.0 / focal_px, 30, &failure);
    ASSERT_TRUE(h) << failure;
    decomposition_rotation += std::pow(logSO3(h->motion().R_cj_ci.transpose() * R).norm(), 2);
    decomposition_normal += std::pow(angleBetween(h->motion().n_ci, kNormal), 2);
    decomposition_translation +=
        std::pow(angleBetween(h->motion().t_over_d.normalized(), v.t_over_d.normalized()), 2);
    std::vector<Vec2> xy_i;
    std::vector<Vec2> xy_j;
    for (size_t k : h->inliers) {
      xy_i.push_back(v.xy_i[k]);
      xy_j.push_back(v.xy_j[k]);
    }
    const auto g = estimatePlaneMotionGivenRotation(xy_i, xy_j, R_gyro, n_prior, false, &failure);
    ASSERT_TRUE(g) << failure;
    gyro_normal += std::pow(angleBetween(g->n_ci, kNormal), 2);
    gyro_translation +=
        std::pow(angleBetween(g->t_over_d.normalized(), v.t_over_d.normalized()), 2);
    const auto f = estimatePlaneMotionGivenRotation(xy_i, xy_j, R_gyro, n_prior, true, &failure);
    ASSERT_TRUE(f) << failure;
    fixed_translation +=
        std::pow(angleBetween(f->t_over_d.normalized(), v.t_over_d.normalized()), 2);
  }
  const auto rms_deg = [&](double sum) { return std::sqrt(sum / kTrials) * 180.0 / M_PI; };
  // The Cramer-Rao bound of the gyro-aided normal: the noise of both images (0.3 px each) taken
  // as sqrt(2) x 0.3 px on the transfer.
  const PlaneViews exact =
      makePlaneViews(R, climbAlongNormal(R, 0.1), kNormal, kDistanceM, 100, 0.0, 100);
  const Eigen::MatrixXd covariance = transferInformation(exact, true).inverse();
  const double bound_deg = std::sqrt(2.0) * 0.3 / focal_px *
                           std::sqrt(covariance(3, 3) + covariance(4, 4)) * 180.0 / M_PI;
  std::printf(
      "along the normal, 0.3 px, %d trials, RMS deg: decomposition rotation %.3f, normal %.3f, "
      "translation direction %.3f; gyro-aided normal %.3f (Cramer-Rao bound %.3f), translation "
      "direction %.3f; prior normal fixed (1.6 deg off): translation direction %.3f\n",
      kTrials, rms_deg(decomposition_rotation), rms_deg(decomposition_normal),
      rms_deg(decomposition_translation), rms_deg(gyro_normal), bound_deg,
      rms_deg(gyro_translation), rms_deg(fixed_translation));
  // Measured: decomposition 0.53 deg of rotation, 6.4 deg of normal and of translation;
  // gyro-aided normal 0.87 deg (the bound 0.81 deg; the gyro's 1e-4 rad adds to it),
  // translation 0.17 deg. The normal is the weakest part of the gyro-aided fit (it moves the
  // image by ~(t / d) |p|^2 per radian, ~0.02 here, a rotation by ~1), so it is compared with
  // the decomposition's normal and its bound, not with the rotation.
  EXPECT_LT(rms_deg(gyro_normal), 0.3 * rms_deg(decomposition_normal));
  EXPECT_LT(rms_deg(gyro_normal), 2.0 * bound_deg);
  EXPECT_LT(rms_deg(gyro_translation), 0.5 * rms_deg(decomposition_rotation));
  EXPECT_LT(rms_deg(gyro_translation), 0.5 * rms_deg(decomposition_translation));
  EXPECT_LT(rms_deg(fixed_translation), 0.5 * rms_deg(decomposition_rotation));
}

}  // namespace
}  // namespace hvio::init
