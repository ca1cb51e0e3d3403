// Whether a config's change against the reference is distinguishable from zero over paired
// datasets: a bootstrap confidence interval of the median and the Wilcoxon signed-rank test.
// Pure functions, deterministic (a fixed seed), so that compare.md is the same on every run.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace hvio::eval {

struct Interval {
  double low = 0.0;
  double high = 0.0;
};

// Percentile-bootstrap 95 % confidence interval of sampleMedian(values) (core/statistics.h):
// kBootstrapResamples resamples of values with replacement, drawn from std::mt19937_64 seeded with
// `seed`; the interval is the 2.5th and 97.5th percentile of the resamples' medians (their order
// statistics 251 and 9750 of 10000). Null for no values.
constexpr size_t kBootstrapResamples = 10000;
constexpr uint64_t kBootstrapSeed = 20261220;  // fixed: the same table on every run
std::optional<Interval> bootstrapMedianInterval(const std::vector<double>& values,
                                                uint64_t seed = kBootstrapSeed);

// Two-sided p-value of the Wilcoxon signed-rank test that the paired differences are symmetric
// about zero. Zero differences are dropped (Wilcoxon's convention, scipy's zero_method="wilcox"),
// tied |differences| get their average rank. With n <= kWilcoxonExactMax differences left the
// p-value is exact: the distribution of the positive rank sum over all 2^n sign assignments of
// these ranks (ties included), p = min(1, 2 min(P(W+ <= w), P(W+ >= w))). Above, the normal
// approximation with the tie correction of the variance and a continuity correction of 0.5 (as
// scipy.stats.wilcoxon(method="approx", correction=True)). Null when no difference is non-zero.
constexpr size_t kWilcoxonExactMax = 25;
std::optional<double> wilcoxonSignedRankP(const std::vector<double>& differences);

}  // namespace hvio::eval
