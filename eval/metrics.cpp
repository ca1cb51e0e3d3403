#include "eval/metrics.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <stdexcept>

#include "core/lie.h"

namespace hvio::eval {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

double wrapDeg(double a) {
  a = std::fmod(a, 360.0);
  if (a > 180.0) a -= 360.0;
  if (a <= -180.0) a += 360.0;
  return a;
}

double rms(double sum_sq, size_t n) { return std::sqrt(sum_sq / static_cast<double>(n)); }

}  // namespace

AxisRmse rmse(const std::vector<Vec3>& errors) {
  if (errors.empty()) throw std::invalid_argument("RMSE of no errors");
  const Vec3 sum_sq =
      std::accumulate(errors.begin(), errors.end(), Vec3::Zero().eval(),
                      [](const Vec3& acc, const Vec3& e) -> Vec3 { return acc + e.cwiseAbs2(); });
  const size_t n = errors.size();
  return {rms(sum_sq.x(), n), rms(sum_sq.y(), n), rms(sum_sq.z(), n), rms(sum_sq.sum(), n)};
}

Vec3 maxAbs(const std::vector<Vec3>& errors) {
  Vec3 m = Vec3::Zero();
  for (const Vec3& e : errors) m = m.cwiseMax(e.cwiseAbs());
  return m;
}

std::vector<double> distanceAlong(const std::vector<Vec3>& points) {
  std::vector<double> along(points.size(), 0.0);
  for (size_t i = 1; i < points.size(); ++i) {
    along[i] = along[i - 1] + (points[i] - points[i - 1]).norm();
  }
  return along;
}

std::vector<double> distanceAlongNoisy(const std::vector<Vec3>& points,
                                       const std::vector<double>& sigma_m, double k) {
  const size_t n = points.size();
  std::vector<double> along(n, 0.0);
  if (n == 0) return along;
  double distance = 0.0;
  std::optional<Vec3> previous_mean;
  size_t start = 0;
  Vec3 sum = Vec3::Zero();
  const auto close_group = [&](size_t end) {
    const Vec3 mean = sum / static_cast<double>(end - start);
    if (previous_mean) distance += (mean - *previous_mean).norm();
    previous_mean = mean;
    std::fill(along.begin() + static_cast<std::ptrdiff_t>(start),
              along.begin() + static_cast<std::ptrdiff_t>(end), distance);
  };
  for (size_t i = 0; i < n; ++i) {
    const auto m = static_cast<double>(i - start);
    if (i > start && (points[i] - sum / m).norm() > k * sigma_m[i] * std::sqrt(1.0 + 1.0 / m)) {
      close_group(i);
      start = i;
      sum = Vec3::Zero();
    }
    sum += points[i];
  }
  close_group(n);
  return along;
}

Vec3 eulerNedDeg(const Mat3& R_n_b) {
  const double pitch = std::asin(std::clamp(-R_n_b(2, 0), -1.0, 1.0));
  const double roll = std::atan2(R_n_b(2, 1), R_n_b(2, 2));
  const double yaw = std::atan2(R_n_b(1, 0), R_n_b(0, 0));
  return Vec3(roll, pitch, yaw) * kRadToDeg;
}

Vec3 eulerErrorDeg(const Mat3& R_n_b_est, const Mat3& R_n_b_ref) {
  const Vec3 d = eulerNedDeg(R_n_b_est) - eulerNedDeg(R_n_b_ref);
  return Vec3(wrapDeg(d.x()), wrapDeg(d.y()), wrapDeg(d.z()));
}

std::vector<RpeSegment> relativePoseError(const PoseSeries& ref, const PoseSeries& est,
                                          const std::vector<double>& along_m, bool has_ref_attitude,
                                          const std::vector<double>& segments_m) {
  const size_t n = ref.p.size();

  std::vector<RpeSegment> results;
  for (const double segment : segments_m) {
    double sum_trans_sq = 0.0;
    double sum_rot_sq = 0.0;
    size_t pairs = 0;
    size_t j = 0;
    for (size_t i = 0; i < n; ++i) {
      j = std::max(j, i);
      while (j < n && along_m[j] - along_m[i] < segment) ++j;
      if (j == n) break;
      const Mat3 R_ref_ij = ref.R[i].transpose() * ref.R[j];
      const Vec3 t_ref_ij = ref.R[i].transpose() * (ref.p[j] - ref.p[i]);
      const Mat3 R_est_ij = est.R[i].transpose() * est.R[j];
      const Vec3 t_est_ij = est.R[i].transpose() * (est.p[j] - est.p[i]);
      const Mat3 R_err = R_ref_ij.transpose() * R_est_ij;
      const Vec3 t_err = R_ref_ij.transpose() * (t_est_ij - t_ref_ij);
      sum_trans_sq += t_err.squaredNorm();
      sum_rot_sq += std::pow(logSO3(R_err).norm() * kRadToDeg, 2);
      ++pairs;
    }
    if (pairs == 0) continue;
    RpeSegment r;
    r.segment_m = segment;
    r.pairs = pairs;
    r.trans_rmse_m = rms(sum_trans_sq, pairs);
    if (has_ref_attitude) r.rot_rmse_deg = rms(sum_rot_sq, pairs);
    results.push_back(r);
  }
  return results;
}

std::vector<double> defaultRpeSegments(double distance_m) {
  std::vector<double> segments;
  for (const double fraction : {0.1, 0.2, 0.3, 0.4, 0.5}) {
    const double d = std::round(fraction * distance_m * 10.0) / 10.0;
    if (d > 0.0 && (segments.empty() || d > segments.back())) segments.push_back(d);
  }
  return segments;
}

}  // namespace hvio::eval
