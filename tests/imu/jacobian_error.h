// Comparison of an analytic Jacobian with test::numericJacobian (tests/test_utils.h).
#pragma once

#include <algorithm>

#include <Eigen/Core>

namespace hvio::test {

// ||A - B|| / max(||B||, floor): relative error of a Jacobian, with an absolute floor for blocks
// that are (near) zero.
template <typename A, typename B>
double relativeError(const A& analytic, const B& numeric, double floor = 1e-3) {
  return (analytic - numeric).norm() / std::max(numeric.norm(), floor);
}

}  // namespace hvio::test
