// Pyramidal Lucas-Kanade tracking with a forward-backward consistency check, shared by the
// temporal (left k -> left k+1) and the stereo (left -> right) matching.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "frontend/frontend_params.h"

namespace hvio::frontend {

// Image pyramid of one image as cv::calcOpticalFlowPyrLK expects it.
struct Pyramid {
  std::vector<cv::Mat> levels;
  cv::Size size;
};

// Builds into *pyramid, reusing its buffers when the size is unchanged (no per-frame
// allocation: at 1280x800 fresh buffers cost a quarter of the frame time in page faults).
void buildPyramid(const cv::Mat& image, const FrontendParams& params, Pyramid* pyramid);

// Tracks points from image a to image b starting at `guess` (same size as points). Returns, per
// point, whether it was tracked, landed inside b and tracks back to within forward_backward_px;
// `tracked` receives the positions in b.
std::vector<bool> trackForwardBackward(const Pyramid& a, const Pyramid& b,
                                       const std::vector<cv::Point2f>& points,
                                       const std::vector<cv::Point2f>& guess,
                                       const FrontendParams& params,
                                       std::vector<cv::Point2f>* tracked);

}  // namespace hvio::frontend
