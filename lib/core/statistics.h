// Small statistics shared by the modules.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace hvio {

// The upper median of v (its middle element once sorted); 0 for an empty v.
inline double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace hvio
