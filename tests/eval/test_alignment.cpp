#include "eval/alignment.h"

#include <gtest/gtest.h>

#include <random>

#include "core/lie.h"

namespace hvio::eval {
namespace {

std::vector<Vec3> randomPoints(size_t n, std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  std::vector<Vec3> points(n);
  for (Vec3& p : points) p = Vec3(u(*rng), u(*rng), 0.3 * u(*rng));
  return points;
}

struct Known {
  Sim3 T;
  std::vector<Vec3> src;
  std::vector<Vec3> dst;
};

Known knownSimilarity(double noise_m, size_t n = 500) {
  std::mt19937 rng(42);
  Known k;
  k.T.scale = 1.7;
  k.T.R = expSO3(Vec3(0.3, -0.5, 2.0));
  k.T.t = Vec3(4.0, -1.0, 2.5);
  k.src = randomPoints(n, &rng);
  std::normal_distribution<double> noise(0.0, noise_m);
  for (const Vec3& p : k.src) k.dst.push_back(k.T * p + Vec3(noise(rng), noise(rng), noise(rng)));
  return k;
}

TEST(Umeyama, RecoversAKnownSimilarityExactlyWithoutNoise) {
  const Known k = knownSimilarity(0.0, 10);
  const Sim3 fit = umeyama(k.src, k.dst, true);
  EXPECT_NEAR(fit.scale, k.T.scale, 1e-12);
  EXPECT_LT(logSO3(fit.R.transpose() * k.T.R).norm(), 1e-12);
  EXPECT_LT((fit.t - k.T.t).norm(), 1e-11);
}

TEST(Umeyama, RecoversAKnownSimilarityUnderNoise) {
  // 500 points spread ~10 m with 1 cm noise: the estimation error scales as
  // noise / (spread sqrt(n)) ~ 0.01 / (6 * 22) ~ 1e-4 (rad, relative scale); 1e-3 is ~10 sigma.
  const Known k = knownSimilarity(0.01);
  const Sim3 fit = umeyama(k.src, k.dst, true);
  EXPECT_NEAR(fit.scale, k.T.scale, 1e-3 * k.T.scale);
  EXPECT_LT(logSO3(fit.R.transpose() * k.T.R).norm(), 1e-3);
  EXPECT_LT((fit.t - k.T.t).norm(), 0.01);
  EXPECT_NEAR(fit.R.determinant(), 1.0, 1e-12);
}

TEST(Umeyama, RigidFitKeepsScaleOne) {
  Known k = knownSimilarity(0.0, 50);
  for (size_t i = 0; i < k.src.size(); ++i) k.dst[i] = k.T.R * k.src[i] + k.T.t;
  const Sim3 fit = umeyama(k.src, k.dst, false);
  EXPECT_EQ(fit.scale, 1.0);
  EXPECT_LT(logSO3(fit.R.transpose() * k.T.R).norm(), 1e-12);
  EXPECT_LT((fit.t - k.T.t).norm(), 1e-11);
}

TEST(Umeyama, NeverReturnsAReflection) {
  // dst is a mirror image of src: the best proper rotation, not the reflection.
  std::mt19937 rng(7);
  const std::vector<Vec3> src = randomPoints(20, &rng);
  std::vector<Vec3> dst;
  for (const Vec3& p : src) dst.push_back(Vec3(p.x(), p.y(), -p.z()));
  EXPECT_NEAR(umeyama(src, dst, false).R.determinant(), 1.0, 1e-12);
}

TEST(Umeyama, TooFewPairsThrow) {
  EXPECT_THROW(umeyama({Vec3::Zero(), Vec3::Ones()}, {Vec3::Zero(), Vec3::Ones()}, false),
               std::invalid_argument);
  EXPECT_THROW(umeyama({Vec3::Zero()}, {Vec3::Zero(), Vec3::Ones()}, false), std::invalid_argument);
}

TEST(PosYaw, RecoversYawAndTranslationOfAZUpWorld) {
  std::mt19937 rng(3);
  const std::vector<Vec3> src = randomPoints(30, &rng);
  const Mat3 R = Eigen::AngleAxisd(-2.5, Vec3::UnitZ()).matrix();
  const Vec3 t(1.0, 2.0, -3.0);
  std::vector<Vec3> dst;
  for (const Vec3& p : src) dst.push_back(R * p + t);
  const Sim3 fit = fitPosYaw(src, dst);
  EXPECT_LT((fit.R - R).norm(), 1e-12);
  EXPECT_LT((fit.t - t).norm(), 1e-11);
  EXPECT_EQ(fit.scale, 1.0);
}

TEST(PosYaw, IgnoresRollAndPitchOfTheData) {
  // A tilted dst cannot be matched by a yaw; the fit still only rotates about z.
  std::mt19937 rng(5);
  const std::vector<Vec3> src = randomPoints(30, &rng);
  const Mat3 R = expSO3(Vec3(0.2, 0.0, 0.7));
  std::vector<Vec3> dst;
  for (const Vec3& p : src) dst.push_back(R * p);
  const Sim3 fit = fitPosYaw(src, dst);
  EXPECT_LT((fit.R * Vec3::UnitZ() - Vec3::UnitZ()).norm(), 1e-12);
}

TEST(PosYaw, TranslationForAGivenYaw) {
  const Sim3 fit = fitTranslationForYaw({Vec3(1, 0, 0)}, {Vec3(0, 1, 5)}, M_PI / 2);
  EXPECT_LT((fit.t - Vec3(0, 0, 5)).norm(), 1e-12);
}

TEST(PosYaw, HorizontalSpreadOfAVerticalLineIsZero) {
  EXPECT_NEAR(horizontalSpread({Vec3(1, 1, 0), Vec3(1, 1, 5), Vec3(1, 1, 9)}), 0.0, 1e-15);
  EXPECT_NEAR(horizontalSpread({Vec3(-1, 0, 0), Vec3(1, 0, 0)}), 1.0, 1e-15);
}

}  // namespace
}  // namespace hvio::eval
