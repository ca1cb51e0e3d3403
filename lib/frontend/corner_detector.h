// Shi-Tomasi corner detection (the minimum eigenvalue of the 3x3 structure tensor, local maxima
// above quality_level times the best, greedy minimum distance) as cv::goodFeaturesToTrack does
// it, but into buffers kept from frame to frame: OpenCV's version allocates ~12 MB of
// temporaries per 1280x800 frame, and their page faults made the detection most of the front
// end's time (bench_frontend: 54 -> 14 ms CPU per 1280x800 stereo frame).
#pragma once

#include <vector>

#include <opencv2/core.hpp>

namespace hvio::frontend {

class CornerDetector {
 public:
  // Up to max_corners corners of the 8-bit image where mask is non-zero, strongest first, no two
  // closer than min_distance_px.
  void detect(const cv::Mat& image, const cv::Mat& mask, int max_corners, double quality_level,
              double min_distance_px, std::vector<cv::Point2f>* corners);

 private:
  struct Candidate {
    float response;
    int x;
    int y;
  };

  cv::Mat dx_, dy_, xx_, xy_, yy_, response_, dilated_;
  std::vector<Candidate> candidates_;
  std::vector<std::vector<cv::Point2f>> grid_;
};

}  // namespace hvio::frontend
