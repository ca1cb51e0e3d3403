// Homography estimation and the normal-based choice of its decomposition (paper eq. 2-5, 21)
// on the synthetic take-off.
#include <gtest/gtest.h>

#include <cstdio>

#include "init/geometry.h"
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

}  // namespace
}  // namespace hvio::init
