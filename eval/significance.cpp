#include "eval/significance.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "core/statistics.h"

namespace hvio::eval {

std::optional<Interval> bootstrapMedianInterval(const std::vector<double>& values, uint64_t seed) {
  if (values.empty()) return std::nullopt;
  std::mt19937_64 rng(seed);
  const uint64_t n = values.size();
  std::vector<double> medians(kBootstrapResamples);
  std::vector<double> sample(values.size());
  for (double& m : medians) {
    // rng() % n rather than std::uniform_int_distribution: the standard fixes mt19937_64's
    // output but not the distribution's algorithm, and the table must not depend on the standard
    // library. The modulo bias is below n / 2^64.
    for (double& s : sample) s = values[rng() % n];
    m = sampleMedian(sample);
  }
  std::sort(medians.begin(), medians.end());
  const size_t low = kBootstrapResamples / 40;  // 2.5 %
  return Interval{medians[low], medians[kBootstrapResamples - 1 - low]};
}

std::optional<double> wilcoxonSignedRankP(const std::vector<double>& differences) {
  std::vector<double> d;
  for (const double x : differences) {
    if (x != 0.0) d.push_back(x);
  }
  const size_t n = d.size();
  if (n == 0) return std::nullopt;
  std::sort(d.begin(), d.end(), [](double a, double b) { return std::abs(a) < std::abs(b); });
  // Twice the ranks: the average rank of a tie group is a half or a whole number, twice it is an
  // integer, so the exact distribution is a count over integer sums.
  std::vector<size_t> ranks2(n);
  size_t positive2 = 0;   // twice W+, the rank sum of the positive differences
  double tie_term = 0.0;  // sum of t^3 - t over the tie groups of size t
  for (size_t i = 0; i < n;) {
    size_t j = i;
    while (j < n && std::abs(d[j]) == std::abs(d[i])) ++j;
    for (size_t k = i; k < j; ++k) {
      ranks2[k] = i + 1 + j;  // ranks i + 1 .. j average to (i + 1 + j) / 2
      if (d[k] > 0.0) positive2 += ranks2[k];
    }
    const double t = static_cast<double>(j - i);
    tie_term += t * t * t - t;
    i = j;
  }
  const double nd = static_cast<double>(n);
  if (n <= kWilcoxonExactMax) {
    // count[s]: the sign assignments whose doubled positive rank sum is s. At most 2^25, exact in
    // a double. The doubled ranks add up to n (n + 1).
    std::vector<double> count(n * (n + 1) + 1, 0.0);
    count[0] = 1.0;
    size_t reach = 0;
    for (const size_t r : ranks2) {
      reach += r;
      for (size_t s = reach; s >= r; --s) count[s] += count[s - r];
    }
    double at_most = 0.0, at_least = 0.0;
    for (size_t s = 0; s < count.size(); ++s) {
      if (s <= positive2) at_most += count[s];
      if (s >= positive2) at_least += count[s];
    }
    return std::min(1.0, 2.0 * std::min(at_most, at_least) / std::ldexp(1.0, static_cast<int>(n)));
  }
  const double mean = nd * (nd + 1.0) / 4.0;
  const double variance = nd * (nd + 1.0) * (2.0 * nd + 1.0) / 24.0 - tie_term / 48.0;
  const double distance = std::abs(0.5 * static_cast<double>(positive2) - mean);
  const double z = std::max(0.0, distance - 0.5) / std::sqrt(variance);
  return std::min(1.0, std::erfc(z / std::sqrt(2.0)));
}

}  // namespace hvio::eval
