#include "frontend/klt.h"

#include <opencv2/video/tracking.hpp>

namespace hvio::frontend {

namespace {

bool inside(const cv::Point2f& p, const cv::Size& size) {
  // One pixel of margin: KLT results at the very border are unreliable.
  return p.x >= 1.0f && p.y >= 1.0f && p.x < static_cast<float>(size.width) - 1.0f &&
         p.y < static_cast<float>(size.height) - 1.0f;
}

std::vector<uchar> runKlt(const Pyramid& from, const Pyramid& to,
                          const std::vector<cv::Point2f>& points, std::vector<cv::Point2f>* out,
                          const FrontendParams& params) {
  std::vector<uchar> status;
  std::vector<float> error;
  const cv::TermCriteria criteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS,
                                  params.klt_max_iterations, 0.01);
  cv::calcOpticalFlowPyrLK(from.levels, to.levels, points, *out, status, error,
                           cv::Size(params.klt_window_px, params.klt_window_px),
                           params.klt_pyramid_levels, criteria, cv::OPTFLOW_USE_INITIAL_FLOW);
  return status;
}

}  // namespace

void buildPyramid(const cv::Mat& image, const FrontendParams& params, Pyramid* pyramid) {
  pyramid->size = image.size();
  cv::buildOpticalFlowPyramid(image, pyramid->levels,
                              cv::Size(params.klt_window_px, params.klt_window_px),
                              params.klt_pyramid_levels);
}

std::vector<bool> trackForwardBackward(const Pyramid& a, const Pyramid& b,
                                       const std::vector<cv::Point2f>& points,
                                       const std::vector<cv::Point2f>& guess,
                                       const FrontendParams& params,
                                       std::vector<cv::Point2f>* tracked) {
  std::vector<bool> ok(points.size(), false);
  if (points.empty()) {
    tracked->clear();
    return ok;
  }
  *tracked = guess;
  const std::vector<uchar> forward = runKlt(a, b, points, tracked, params);
  std::vector<cv::Point2f> back = points;
  const std::vector<uchar> backward = runKlt(b, a, *tracked, &back, params);
  const double max_sq = params.forward_backward_px * params.forward_backward_px;
  for (size_t k = 0; k < points.size(); ++k) {
    const cv::Point2f d = back[k] - points[k];
    ok[k] = forward[k] && backward[k] && inside((*tracked)[k], b.size) &&
            static_cast<double>(d.dot(d)) <= max_sq;
  }
  return ok;
}

}  // namespace hvio::frontend
