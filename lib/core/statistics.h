// Small statistics shared by the modules.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

#include "core/types.h"

namespace hvio {

// Root mean square deviation of the vectors from their mean, sqrt(mean |v - mean|^2) (the norm of
// the per-axis standard deviations); 0 for none.
inline double rmsDeviation(const std::vector<Vec3>& values) {
  if (values.empty()) return 0.0;
  Vec3 mean = Vec3::Zero();
  for (const Vec3& v : values) mean += v;
  mean /= static_cast<double>(values.size());
  double sum = 0.0;
  for (const Vec3& v : values) sum += (v - mean).squaredNorm();
  return std::sqrt(sum / static_cast<double>(values.size()));
}

// The q-quantile of v (q clamped to [0, 1]) as its element of rank floor(q n) once sorted (the
// last for q = 1; for n <= 10 the 0.9-quantile is the largest); 0 for an empty v.
inline double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const double q01 = std::clamp(q, 0.0, 1.0);
  const size_t rank =
      std::min(v.size() - 1, static_cast<size_t>(q01 * static_cast<double>(v.size())));
  const auto it = v.begin() + static_cast<std::ptrdiff_t>(rank);
  std::nth_element(v.begin(), it, v.end());
  return *it;
}

// The upper median of v (its middle element once sorted); 0 for an empty v.
inline double median(std::vector<double> v) { return quantile(std::move(v), 0.5); }

// The sample median of v, as numpy and evo report it: the middle element once sorted, the mean
// of the two middle ones for an even count; 0 for an empty v. For the tables users compare.
inline double sampleMedian(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const size_t n = v.size();
  const auto upper = v.begin() + static_cast<std::ptrdiff_t>(n / 2);
  std::nth_element(v.begin(), upper, v.end());
  if (n % 2 == 1) return *upper;
  return 0.5 * (*upper + *std::max_element(v.begin(), upper));
}

}  // namespace hvio
