#include "frontend/corner_detector.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace hvio::frontend {

void CornerDetector::detect(const cv::Mat& image, const cv::Mat& mask, int max_corners,
                            double quality_level, double min_distance_px,
                            std::vector<cv::Point2f>* corners) {
  corners->clear();
  if (max_corners <= 0) return;
  cv::Sobel(image, dx_, CV_32F, 1, 0, 3);
  cv::Sobel(image, dy_, CV_32F, 0, 1, 3);
  cv::multiply(dx_, dx_, xx_);
  cv::multiply(dx_, dy_, xy_);
  cv::multiply(dy_, dy_, yy_);
  const cv::Size block(3, 3);
  cv::boxFilter(xx_, xx_, -1, block, cv::Point(-1, -1), false, cv::BORDER_REFLECT_101);
  cv::boxFilter(xy_, xy_, -1, block, cv::Point(-1, -1), false, cv::BORDER_REFLECT_101);
  cv::boxFilter(yy_, yy_, -1, block, cv::Point(-1, -1), false, cv::BORDER_REFLECT_101);
  response_.create(image.size(), CV_32F);
  for (int y = 0; y < image.rows; ++y) {
    const float* a = xx_.ptr<float>(y);
    const float* b = xy_.ptr<float>(y);
    const float* c = yy_.ptr<float>(y);
    float* r = response_.ptr<float>(y);
    for (int x = 0; x < image.cols; ++x) {
      // Smaller eigenvalue of [a b; b c].
      const float half_diff = 0.5f * (a[x] - c[x]);
      r[x] = 0.5f * (a[x] + c[x]) - std::sqrt(half_diff * half_diff + b[x] * b[x]);
    }
  }
  double best = 0.0;
  cv::minMaxLoc(response_, nullptr, &best, nullptr, nullptr, mask);
  if (!(best > 0.0)) return;
  cv::dilate(response_, dilated_, cv::Mat());
  const float threshold = static_cast<float>(best * quality_level);

  candidates_.clear();
  for (int y = 1; y + 1 < image.rows; ++y) {
    const float* r = response_.ptr<float>(y);
    const float* d = dilated_.ptr<float>(y);
    const uchar* m = mask.empty() ? nullptr : mask.ptr<uchar>(y);
    for (int x = 1; x + 1 < image.cols; ++x) {
      if (r[x] > threshold && r[x] == d[x] && (!m || m[x])) candidates_.push_back({r[x], x, y});
    }
  }
  std::sort(candidates_.begin(), candidates_.end(), [](const Candidate& a, const Candidate& b) {
    return a.response > b.response ||
           (a.response == b.response && (a.y < b.y || (a.y == b.y && a.x < b.x)));
  });

  // Greedy minimum distance on a grid of min_distance cells: only the 3x3 neighbourhood of a
  // candidate's cell can hold a corner that is too close.
  const double cell = std::max(min_distance_px, 1.0);
  const int cols = static_cast<int>(std::ceil(image.cols / cell));
  const int rows = static_cast<int>(std::ceil(image.rows / cell));
  grid_.resize(static_cast<size_t>(cols) * static_cast<size_t>(rows));
  for (auto& g : grid_) g.clear();
  const double min_sq = min_distance_px * min_distance_px;
  for (const Candidate& c : candidates_) {
    const int gx = static_cast<int>(c.x / cell);
    const int gy = static_cast<int>(c.y / cell);
    bool free = true;
    for (int yy = std::max(gy - 1, 0); free && yy <= std::min(gy + 1, rows - 1); ++yy) {
      for (int xx = std::max(gx - 1, 0); free && xx <= std::min(gx + 1, cols - 1); ++xx) {
        for (const cv::Point2f& p :
             grid_[static_cast<size_t>(yy) * static_cast<size_t>(cols) + static_cast<size_t>(xx)]) {
          const double ddx = p.x - c.x;
          const double ddy = p.y - c.y;
          if (ddx * ddx + ddy * ddy < min_sq) {
            free = false;
            break;
          }
        }
      }
    }
    if (!free) continue;
    const cv::Point2f p(static_cast<float>(c.x), static_cast<float>(c.y));
    grid_[static_cast<size_t>(gy) * static_cast<size_t>(cols) + static_cast<size_t>(gx)].push_back(
        p);
    corners->push_back(p);
    if (static_cast<int>(corners->size()) >= max_corners) return;
  }
}

}  // namespace hvio::frontend
