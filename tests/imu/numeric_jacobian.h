// The one central-difference helper every analytic Jacobian test uses.
#pragma once

#include <Eigen/Core>

namespace hvio::test {

// d f / d delta at delta = 0 by central differences, f: R^N -> R^M.
template <int M, int N, typename F>
Eigen::Matrix<double, M, N> numericJacobian(const F& f, double step = 1e-6) {
  Eigen::Matrix<double, M, N> J;
  for (int k = 0; k < N; ++k) {
    Eigen::Matrix<double, N, 1> d = Eigen::Matrix<double, N, 1>::Zero();
    d[k] = step;
    J.col(k) = (f(d) - f(-d)) / (2.0 * step);
  }
  return J;
}

// ||A - B|| / max(||B||, floor): relative error of a Jacobian, with an absolute floor for
// blocks that are (near) zero.
template <typename A, typename B>
double relativeError(const A& analytic, const B& numeric, double floor = 1e-3) {
  return (analytic - numeric).norm() / std::max(numeric.norm(), floor);
}

}  // namespace hvio::test
