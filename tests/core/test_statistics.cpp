// quantile(), median() and sampleMedian() on hand-sorted vectors.
#include <vector>

#include <gtest/gtest.h>

#include "core/statistics.h"

namespace hvio {
namespace {

TEST(Statistics, QuantileIsTheElementOfRankFloorQn) {
  const std::vector<double> v = {5, 1, 4, 2, 3, 10, 7, 6, 9, 8};  // 1..10 shuffled
  EXPECT_EQ(quantile(v, 0.0), 1.0);
  EXPECT_EQ(quantile(v, 0.9), 10.0);  // rank 9
  EXPECT_EQ(quantile(v, 0.85), 9.0);  // rank 8
  EXPECT_EQ(quantile(v, 1.0), 10.0);
  EXPECT_EQ(quantile(v, -0.5), 1.0);  // clamped
  EXPECT_EQ(quantile(v, 2.0), 10.0);
  EXPECT_EQ(median(v), 6.0);  // the upper median
  EXPECT_EQ(median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_EQ(quantile({}, 0.5), 0.0);
  EXPECT_EQ(median({}), 0.0);
}

// What numpy.median gives: the mean of the two middle values for an even count.
TEST(Statistics, SampleMedianAveragesTheMiddlePair) {
  EXPECT_EQ(sampleMedian({5, 1, 4, 2, 3, 10, 7, 6, 9, 8}), 5.5);
  EXPECT_EQ(sampleMedian({3.0, 1.0, 2.0}), 2.0);
  EXPECT_EQ(sampleMedian({-21.5, 4.0, -14.5, -40.0}), -18.0);
  EXPECT_EQ(sampleMedian({7.0}), 7.0);
  EXPECT_EQ(sampleMedian({}), 0.0);
}

}  // namespace
}  // namespace hvio
