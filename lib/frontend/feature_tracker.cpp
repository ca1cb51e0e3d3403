#include "frontend/feature_tracker.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/lie.h"
#include "core/statistics.h"
#include "core/time.h"

namespace hvio::frontend {

namespace {

Vec2 toVec(const cv::Point2f& p) { return Vec2(p.x, p.y); }
cv::Point2f toPoint(const Vec2& v) {
  return cv::Point2f(static_cast<float>(v.x()), static_cast<float>(v.y()));
}

// Undistorted normalized coordinates seen through a virtual pinhole of focal f centred in the
// image, so that RANSAC thresholds are in pixels (as VINS-Fusion does).
cv::Point2f virtualPixel(const Vec2& xy, const CameraModel& cam) {
  return toPoint(cam.fu() * xy + Vec2(cam.width() / 2.0, cam.height() / 2.0));
}

// Minimum number of correspondences of the 8-point fundamental-matrix RANSAC.
constexpr size_t kMinRansacPoints = 8;

}  // namespace

FeatureTracker::FeatureTracker(const FrontendParams& params, const Calibration& calibration)
    : params_(params), calibration_(calibration) {
  const SE3 T_c1_c0 = calibration.T_c0_c1().inverse();
  R_c1_c0_ = T_c1_c0.rotation();
  t_c1_c0_ = T_c1_c0.translation();
  essential_c1_c0_ = hat(t_c1_c0_) * R_c1_c0_;
}

void FeatureTracker::checkImage(const cv::Mat& image, const CameraModel& model,
                                const char* which) const {
  if (image.type() != CV_8UC1 || image.cols != model.width() || image.rows != model.height()) {
    throw std::invalid_argument(std::string("FeatureTracker: ") + which +
                                " image is not 8-bit gray of the calibrated size " +
                                std::to_string(model.width()) + "x" +
                                std::to_string(model.height()));
  }
}

FrameFeatures FeatureTracker::process(const StereoFrame& frame) {
  checkImage(frame.left, calibration_.cam0.model, "left");
  checkImage(frame.right, calibration_.cam1.model, "right");
  FrameFeatures out;
  out.t_ns = frame.t_ns;
  buildPyramid(frame.left, params_, &left_);
  if (params_.stereo_equalize_gain) left_mean_ = cv::mean(frame.left)[0];
  if (has_previous_) trackTemporal(nsToSeconds(frame.t_ns - previous_t_ns_), &out.stats);
  detectNew(frame.left, &out.stats);
  out.features = tracks_;
  matchStereo(frame.right, &out);
  chooseKeyframe(&out);
  out.stats.coverage = coverage();
  std::swap(previous_left_, left_);
  has_previous_ = true;
  previous_t_ns_ = frame.t_ns;
  return out;
}

void FeatureTracker::trackTemporal(double dt_s, FrameStats* stats) {
  std::vector<cv::Point2f> points;
  for (const FeatureObservation& f : tracks_) points.push_back(toPoint(f.uv_px));
  std::vector<cv::Point2f> tracked;
  const std::vector<bool> ok =
      trackForwardBackward(previous_left_, left_, points, points, params_, &tracked);
  const CameraModel& cam = calibration_.cam0.model;
  std::vector<FeatureObservation> kept;
  std::vector<Vec2> prev_xy;
  for (size_t k = 0; k < tracks_.size(); ++k) {
    if (!ok[k]) continue;
    FeatureObservation f = tracks_[k];
    const Vec2 uv = toVec(tracked[k]);
    const Vec2 xy = cam.pixelToNormalized(uv);
    if (dt_s > 0.0) {
      f.velocity_px_per_s = (uv - f.uv_px) / dt_s;
      f.velocity_xy_per_s = (xy - f.xy) / dt_s;
    }
    prev_xy.push_back(f.xy);
    f.uv_px = uv;
    f.xy = xy;
    ++f.age;
    kept.push_back(f);
  }
  stats->rejected_flow = static_cast<int>(tracks_.size() - kept.size());
  tracks_ = std::move(kept);
  rejectWithRansac(prev_xy, stats);
  stats->tracked = static_cast<int>(tracks_.size());
}

void FeatureTracker::rejectWithRansac(const std::vector<Vec2>& prev_xy, FrameStats* stats) {
  if (tracks_.size() < kMinRansacPoints) return;
  const CameraModel& cam = calibration_.cam0.model;
  std::vector<cv::Point2f> a;
  std::vector<cv::Point2f> b;
  for (size_t k = 0; k < tracks_.size(); ++k) {
    a.push_back(virtualPixel(prev_xy[k], cam));
    b.push_back(virtualPixel(tracks_[k].xy, cam));
  }
  std::vector<uchar> inlier;
  cv::findFundamentalMat(a, b, cv::FM_RANSAC, params_.ransac_threshold_px,
                         params_.ransac_confidence, inlier);
  // A degenerate configuration (e.g. no motion at all) yields no model: keep every track.
  if (inlier.size() != tracks_.size()) return;
  std::vector<FeatureObservation> kept;
  for (size_t k = 0; k < tracks_.size(); ++k) {
    if (inlier[k]) kept.push_back(tracks_[k]);
  }
  stats->rejected_ransac = static_cast<int>(tracks_.size() - kept.size());
  tracks_ = std::move(kept);
}

void FeatureTracker::detectNew(const cv::Mat& left, FrameStats* stats) {
  // Older tracks first: they win the minimum-distance competition (VINS-Fusion setMask).
  std::stable_sort(
      tracks_.begin(), tracks_.end(),
      [](const FeatureObservation& a, const FeatureObservation& b) { return a.age > b.age; });
  mask_.create(left.size(), CV_8UC1);
  mask_.setTo(cv::Scalar(255));
  const int radius = static_cast<int>(params_.min_distance_px);
  std::vector<FeatureObservation> kept;
  for (const FeatureObservation& f : tracks_) {
    const cv::Point p(static_cast<int>(f.uv_px.x()), static_cast<int>(f.uv_px.y()));
    if (mask_.at<uchar>(p) == 0) continue;
    cv::circle(mask_, p, radius, cv::Scalar(0), cv::FILLED);
    kept.push_back(f);
  }
  stats->tracked = static_cast<int>(kept.size());
  tracks_ = std::move(kept);

  const int budget = params_.max_features - static_cast<int>(tracks_.size());
  if (budget <= 0) return;
  detector_.detect(left, mask_, budget, params_.quality_level, params_.min_distance_px, &corners_);
  const CameraModel& cam = calibration_.cam0.model;
  for (const cv::Point2f& c : corners_) {
    FeatureObservation f;
    f.id = next_id_++;
    f.uv_px = toVec(c);
    f.xy = cam.pixelToNormalized(f.uv_px);
    tracks_.push_back(f);
  }
  stats->detected = static_cast<int>(corners_.size());
}

void FeatureTracker::matchStereo(const cv::Mat& right, FrameFeatures* out) {
  if (out->features.empty()) {
    stereo_offset_px_.clear();
    median_stereo_offset_px_.reset();
    return;
  }
  const CameraModel& cam1 = calibration_.cam1.model;
  const bool seed_tracks = params_.stereo_seed == FrontendParams::StereoSeed::kTrack;
  std::vector<cv::Point2f> points;
  std::vector<cv::Point2f> at_infinity;
  std::vector<cv::Point2f> guess;
  for (const FeatureObservation& f : out->features) {
    points.push_back(toPoint(f.uv_px));
    // The point at infinity, which undoes the rotation between the cameras.
    Vec2 uv1 = f.uv_px;
    cam1.project(R_c1_c0_ * Vec3(f.xy.x(), f.xy.y(), 1.0), &uv1);
    at_infinity.push_back(toPoint(uv1));
    if (seed_tracks) {
      const auto offset = stereo_offset_px_.find(f.id);
      if (offset != stereo_offset_px_.end()) {
        uv1 += offset->second;
      } else if (median_stereo_offset_px_) {
        uv1 += *median_stereo_offset_px_;
      }
    }
    guess.push_back(toPoint(uv1));
  }
  const double right_mean = params_.stereo_equalize_gain ? cv::mean(right)[0] : 0.0;
  if (right_mean > 0.0) {
    right.convertTo(equalized_right_, CV_8U, left_mean_ / right_mean);
    buildPyramid(equalized_right_, params_, &right_);
  } else {
    buildPyramid(right, params_, &right_);
  }
  std::vector<cv::Point2f> matched;
  const std::vector<bool> ok =
      trackForwardBackward(left_, right_, points, guess, params_, &matched);
  std::unordered_map<int64_t, Vec2> offsets;
  std::vector<double> offset_x;
  std::vector<double> offset_y;
  for (size_t k = 0; k < ok.size(); ++k) {
    FeatureObservation& f = out->features[k];
    RightObservation r;
    r.uv_px = toVec(matched[k]);
    r.xy = cam1.pixelToNormalized(r.uv_px);
    if (ok[k] && stereoConsistent(f.xy, r.xy)) {
      f.right = r;
      ++out->stats.stereo_matches;
      if (seed_tracks) {
        const Vec2 offset = r.uv_px - toVec(at_infinity[k]);
        offsets[f.id] = offset;
        offset_x.push_back(offset.x());
        offset_y.push_back(offset.y());
      }
    } else {
      ++out->stats.rejected_stereo;
    }
  }
  if (seed_tracks) {
    stereo_offset_px_ = std::move(offsets);
    median_stereo_offset_px_.reset();
    if (!offset_x.empty()) median_stereo_offset_px_ = Vec2(median(offset_x), median(offset_y));
  }
}

bool FeatureTracker::stereoConsistent(const Vec2& xy0, const Vec2& xy1) const {
  const Vec3 b0(xy0.x(), xy0.y(), 1.0);
  const Vec3 b1(xy1.x(), xy1.y(), 1.0);
  const Vec3 line = essential_c1_c0_ * b0;
  const double line_norm = line.head<2>().norm();
  if (line_norm > 0.0) {
    const double distance_px = std::abs(b1.dot(line)) / line_norm * calibration_.cam1.model.fu();
    if (distance_px > params_.stereo_epipolar_px) return false;
  }
  // Depths along both rays: depth0 * R b0 + t = depth1 * b1, in the least-squares sense.
  Eigen::Matrix<double, 3, 2> A;
  A.col(0) = R_c1_c0_ * b0;
  A.col(1) = -b1;
  const Vec2 depths = A.colPivHouseholderQr().solve(-t_c1_c0_);
  return depths.x() >= params_.stereo_min_depth_m && depths.x() <= params_.stereo_max_depth_m &&
         depths.y() > 0.0;
}

void FeatureTracker::chooseKeyframe(FrameFeatures* out) {
  FrameStats& stats = out->stats;
  int common = 0;
  double parallax_sum = 0.0;
  for (const FeatureObservation& f : out->features) {
    const auto it = keyframe_xy_.find(f.id);
    if (it == keyframe_xy_.end()) continue;
    ++common;
    parallax_sum += (f.xy - it->second).norm() * calibration_.cam0.model.fu();
  }
  stats.parallax_px = common > 0 ? parallax_sum / common : 0.0;
  stats.keyframe = keyframe_xy_.empty() || common < params_.keyframe_min_tracks ||
                   stats.parallax_px >= params_.keyframe_parallax_px;
  if (!stats.keyframe) return;
  keyframe_xy_.clear();
  for (const FeatureObservation& f : out->features) keyframe_xy_.emplace(f.id, f.xy);
}

double FeatureTracker::coverage() const {
  const CameraModel& cam = calibration_.cam0.model;
  const int cols = params_.coverage_grid_cols;
  const int rows = params_.coverage_grid_rows;
  std::vector<bool> occupied(static_cast<size_t>(cols) * static_cast<size_t>(rows), false);
  for (const FeatureObservation& f : tracks_) {
    const int c = std::clamp(static_cast<int>(f.uv_px.x() * cols / cam.width()), 0, cols - 1);
    const int r = std::clamp(static_cast<int>(f.uv_px.y() * rows / cam.height()), 0, rows - 1);
    occupied[static_cast<size_t>(r) * static_cast<size_t>(cols) + static_cast<size_t>(c)] = true;
  }
  return static_cast<double>(std::count(occupied.begin(), occupied.end(), true)) /
         static_cast<double>(cols * rows);
}

}  // namespace hvio::frontend
