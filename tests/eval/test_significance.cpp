#include "eval/significance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

namespace hvio::eval {
namespace {

// Two-sided exact p-value by brute force over all 2^n sign assignments: the share whose positive
// rank sum is at least as far from its mean n (n + 1) / 4 as the observed one. ranks are the
// (average) ranks of |d| in the order of d.
double bruteForceP(const std::vector<double>& d, const std::vector<double>& ranks) {
  const size_t n = d.size();
  double observed = 0.0, total = 0.0;
  for (size_t i = 0; i < n; ++i) {
    total += ranks[i];
    if (d[i] > 0.0) observed += ranks[i];
  }
  const double mean = total / 2.0;
  size_t extreme = 0;
  for (uint32_t signs = 0; signs < (1u << n); ++signs) {
    double w = 0.0;
    for (size_t i = 0; i < n; ++i) {
      if (signs & (1u << i)) w += ranks[i];
    }
    if (std::abs(w - mean) >= std::abs(observed - mean) - 1e-9) ++extreme;
  }
  return static_cast<double>(extreme) / static_cast<double>(1u << n);
}

// Darwin's Zea mays data as in Fisher (1935) and scipy.stats.wilcoxon's documentation: the
// cross- minus self-fertilized height differences (eighths of an inch). scipy 1.10:
// wilcoxon(d) = (24.0, 0.041259765625) exact, method="approx" 0.043772323763041174.
const std::vector<double> kDarwin = {6, 8, 14, 16, 23, 24, 28, 29, 41, -48, 49, 56, 60, -67, 75};

TEST(Significance, WilcoxonExactAgreesWithScipyOnDarwinsData) {
  EXPECT_NEAR(*wilcoxonSignedRankP(kDarwin), 0.041259765625, 1e-15);
  // The sign of every difference turned: the same two-sided p.
  std::vector<double> flipped;
  for (const double x : kDarwin) flipped.push_back(-x);
  EXPECT_NEAR(*wilcoxonSignedRankP(flipped), 0.041259765625, 1e-15);
}

TEST(Significance, WilcoxonExactWithTiesAndZerosAgreesWithEnumeration) {
  // Zeros dropped; |d| 0.5, 1.0 (x2), 1.5, 2.0 (x3), 2.5, 3.0 -> ranks 1, 2.5, 2.5, 4, 6, 6, 6,
  // 8, 9.
  const std::vector<double> d = {1.5, -0.5, 2.0, 2.0, -1.0, 3.0, 0.0, 1.0, 2.5, -2.0, 0.0};
  const std::vector<double> nonzero = {1.5, -0.5, 2.0, 2.0, -1.0, 3.0, 1.0, 2.5, -2.0};
  const std::vector<double> ranks = {4, 1, 6, 6, 2.5, 9, 2.5, 8, 6};
  EXPECT_NEAR(*wilcoxonSignedRankP(d), bruteForceP(nonzero, ranks), 1e-12);
  // Small samples: one difference can never be significant; two of one sign give 0.5.
  EXPECT_DOUBLE_EQ(*wilcoxonSignedRankP({0.3}), 1.0);
  EXPECT_DOUBLE_EQ(*wilcoxonSignedRankP({1.0, 2.0}), 0.5);
  EXPECT_DOUBLE_EQ(*wilcoxonSignedRankP({-1.0, 2.0, 3.0}), 0.5);
}

TEST(Significance, WilcoxonApproximationAboveTheExactLimitAgreesWithScipy) {
  // 1..30 with 4, 11 and 21 negative: no ties; scipy 1.10 wilcoxon(d, method="approx",
  // correction=True) = (36.0, 5.544688150746612e-05).
  std::vector<double> d;
  for (int i = 1; i <= 30; ++i) d.push_back(i == 4 || i == 11 || i == 21 ? -i : i);
  EXPECT_NEAR(*wilcoxonSignedRankP(d), 5.544688150746612e-05, 1e-15);
  // Many ties (each value three times): (112.5, 0.01340082209336582).
  std::vector<double> tied;
  for (int k = 0; k < 3; ++k) {
    for (const double x : {0.3, -0.1, 0.3, 0.2, -0.2, 0.3, 0.4, 0.1, -0.4, 0.5}) tied.push_back(x);
  }
  EXPECT_NEAR(*wilcoxonSignedRankP(tied), 0.01340082209336582, 1e-12);
}

TEST(Significance, WilcoxonOfNothingIsNull) {
  EXPECT_FALSE(wilcoxonSignedRankP({}));
  EXPECT_FALSE(wilcoxonSignedRankP({0.0, 0.0}));
}

TEST(Significance, BootstrapIntervalMatchesTheExactBootstrapDistribution) {
  // 11 values: a resample's (upper) median is at most the k-th smallest value when 6 or more of
  // its 11 draws are, P = P(Binomial(11, k / 11) >= 6): 0.0072 for k = 2, 0.0512 for k = 3, 0.9488
  // for k = 8 and 0.9928 for k = 9. So the 2.5 % and 97.5 % quantiles are the 3rd and 9th
  // smallest values, far (over 10 standard errors of 10000 resamples) from the next ones.
  const std::vector<double> v = {5, -3, 12, 0.5, 8, 1, 20, -7, 3, 15, 9};
  const Interval ci = *bootstrapMedianInterval(v);
  EXPECT_EQ(ci.low, 0.5);
  EXPECT_EQ(ci.high, 12.0);
}

TEST(Significance, BootstrapIntervalIsDeterministic) {
  const std::vector<double> v = {-38.4, -12.0, 5.5, -60.1, -20.0, 3.2, -44.0};
  const Interval a = *bootstrapMedianInterval(v);
  const Interval b = *bootstrapMedianInterval(v);
  EXPECT_EQ(a.low, b.low);
  EXPECT_EQ(a.high, b.high);
  EXPECT_LE(a.low, -20.0);  // the median lies inside
  EXPECT_GE(a.high, -20.0);
  EXPECT_FALSE(bootstrapMedianInterval({}));
  const Interval one = *bootstrapMedianInterval({-7.5});
  EXPECT_EQ(one.low, -7.5);
  EXPECT_EQ(one.high, -7.5);
}

}  // namespace
}  // namespace hvio::eval
