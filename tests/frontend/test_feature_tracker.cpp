// Front end on synthetic views of a texture through known warps: tracking and stereo accuracy,
// outlier rejection, ids, budget, coverage, keyframes, velocities and error paths.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <vector>

#include "core/error.h"
#include "frontend/corner_detector.h"
#include "frontend/feature_tracker.h"
#include "frontend/synthetic_images.h"
#include "io/config.h"

namespace hvio::frontend {
namespace {

const cv::Size kImage(640, 400);
constexpr double kFocalPx = 400.0;
constexpr double kBaselineM = 0.1;
constexpr int64_t kT0Ns = 1'000'000'000'000'000;
constexpr int64_t kFramePeriodNs = 50'000'000;  // 20 Hz
constexpr double kDimmerRightGain = 0.96;
constexpr int kSeedFrames = 10;

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(q * static_cast<double>(v.size() - 1))];
}

class TrackerTest : public ::testing::Test {
 protected:
  // A stereo frame of the texture seen through A on the left; the right view is the left one
  // shifted by disparity_px (a fronto-parallel plane) and dv_px vertically.
  StereoFrame frame(int index, const cv::Matx23d& A, double disparity_px = 10.0,
                    double dv_px = 0.0) const {
    StereoFrame f;
    f.t_ns = kT0Ns + index * kFramePeriodNs;
    f.left = test::warpView(texture_, A, kImage);
    const cv::Matx23d A_right(A(0, 0), A(0, 1), A(0, 2) - disparity_px, A(1, 0), A(1, 1),
                              A(1, 2) + dv_px);
    f.right = test::warpView(texture_, A_right, kImage);
    return f;
  }

  cv::Mat texture_ = test::makeTexture(kImage, 7);
  Calibration calib_ = test::pinholeStereo(kImage, kFocalPx, kBaselineM);
  FrontendParams params_;
};

TEST_F(TrackerTest, TracksWarpedViewsWithSubPixelError) {
  FeatureTracker tracker(params_, calib_);
  const cv::Matx23d A0 = test::affine(kImage, 0.0, 0.0, 0.0);
  const cv::Matx23d A1 = test::affine(kImage, 0.02, 4.3, -2.7);
  const FrameFeatures f0 = tracker.process(frame(0, A0));
  const FrameFeatures f1 = tracker.process(frame(1, A1));
  std::map<int64_t, Vec2> first;
  for (const FeatureObservation& f : f0.features) first[f.id] = f.uv_px;
  std::vector<double> errors;
  for (const FeatureObservation& f : f1.features) {
    if (f.age < 2) continue;
    ASSERT_TRUE(first.count(f.id)) << "a tracked feature keeps its id";
    errors.push_back((f.uv_px - test::mapBetweenViews(A0, A1, first[f.id])).norm());
  }
  ASSERT_GT(errors.size(), 100u) << "most of the 150 features survive a small warp";
  // Bilinear warps of a smooth texture: KLT converges to ~0.05 px; 0.1 px median and 0.3 px at
  // 95 % leave room for interpolation artefacts, far below the 1 px a wrong track would give.
  EXPECT_LT(percentile(errors, 0.5), 0.1);
  EXPECT_LT(percentile(errors, 0.95), 0.3);
  EXPECT_EQ(f1.stats.tracked, static_cast<int>(errors.size()));
}

TEST_F(TrackerTest, StereoMatchesFollowTheDisparity) {
  FeatureTracker tracker(params_, calib_);
  const double disparity_px = 12.5;
  const FrameFeatures f = tracker.process(frame(0, test::affine(kImage, 0, 0, 0), disparity_px));
  std::vector<double> errors;
  for (const FeatureObservation& obs : f.features) {
    if (!obs.right) continue;
    errors.push_back((obs.right->uv_px - (obs.uv_px - Vec2(disparity_px, 0))).norm());
  }
  EXPECT_GT(f.stats.stereo_matches, 130);
  EXPECT_EQ(f.stats.stereo_matches, static_cast<int>(errors.size()));
  EXPECT_LT(percentile(errors, 0.5), 0.1);  // same justification as the temporal bound
  EXPECT_LT(percentile(errors, 0.95), 0.3);
}

TEST_F(TrackerTest, StereoRejectsMatchesOffTheEpipolarLine) {
  FeatureTracker tracker(params_, calib_);
  // A 6 px vertical offset is 3x the epipolar tolerance of a horizontal-baseline rig.
  const FrameFeatures f = tracker.process(frame(0, test::affine(kImage, 0, 0, 0), 10.0, 6.0));
  EXPECT_EQ(f.stats.stereo_matches, 0);
  EXPECT_EQ(f.stats.rejected_stereo, static_cast<int>(f.features.size()));
}

TEST_F(TrackerTest, StereoRejectsNegativeDepth) {
  FeatureTracker tracker(params_, calib_);
  // The right view shifted the wrong way: the rays meet behind the cameras.
  const FrameFeatures f = tracker.process(frame(0, test::affine(kImage, 0, 0, 0), -10.0));
  EXPECT_EQ(f.stats.stereo_matches, 0);
}

TEST_F(TrackerTest, RansacRejectsAnIndependentlyMovingPatch) {
  FeatureTracker tracker(params_, calib_);
  const cv::Matx23d A0 = test::affine(kImage, 0, 0, 0);
  const cv::Matx23d A1 = test::affine(kImage, 0, 3.0, -2.0);
  const FrameFeatures f0 = tracker.process(frame(0, A0));
  StereoFrame next = frame(1, A1);
  // A 200x200 block that turns by 0.15 rad about the image centre instead of following the
  // global motion. (A block that only translates differently would not do: a second planar
  // motion is explained by a rigid epipolar geometry, F = [e']x H, and is no outlier for F.)
  const cv::Rect patch(220, 100, 200, 200);
  const cv::Mat moved = test::warpView(texture_, test::affine(kImage, 0.15, 0, 0), kImage);
  moved(patch).copyTo(next.left(patch));
  const FrameFeatures f1 = tracker.process(next);
  std::map<int64_t, Vec2> first;
  for (const FeatureObservation& f : f0.features) first[f.id] = f.uv_px;
  int kept = 0;
  int wrong_kept = 0;
  for (const FeatureObservation& f : f1.features) {
    if (f.age < 2) continue;
    ++kept;
    const double error_px = (f.uv_px - test::mapBetweenViews(A0, A1, first[f.id])).norm();
    if (error_px < 1.0) continue;  // 1 px = the RANSAC threshold
    ++wrong_kept;
    // Only the patch moves wrongly.
    EXPECT_TRUE(
        patch.contains(cv::Point(static_cast<int>(f.uv_px.x()), static_cast<int>(f.uv_px.y()))));
  }
  // The fundamental matrix only sees error across epipolar lines: a wrong track displaced along
  // its line survives. With the patch's rotational motion that is a minority; at least 3/4 of the
  // wrong tracks must go.
  EXPECT_GT(f1.stats.rejected_ransac, 5);
  EXPECT_LE(4 * wrong_kept, f1.stats.rejected_ransac + wrong_kept)
      << wrong_kept << " wrong tracks kept, " << f1.stats.rejected_ransac << " rejected";
  EXPECT_GT(kept, 50);
}

TEST_F(TrackerTest, DetectionRespectsBudgetAndMinimumDistance) {
  params_.max_features = 60;
  params_.min_distance_px = 40.0;
  FeatureTracker tracker(params_, calib_);
  const FrameFeatures f = tracker.process(frame(0, test::affine(kImage, 0, 0, 0)));
  EXPECT_LE(f.features.size(), 60u);
  EXPECT_GT(f.features.size(), 40u);
  for (size_t a = 0; a < f.features.size(); ++a) {
    for (size_t b = a + 1; b < f.features.size(); ++b) {
      EXPECT_GE((f.features[a].uv_px - f.features[b].uv_px).norm(), 40.0 - 1e-6);
    }
  }
}

TEST_F(TrackerTest, CoverageCountsOccupiedCells) {
  FeatureTracker tracker(params_, calib_);
  StereoFrame f = frame(0, test::affine(kImage, 0, 0, 0));
  // Flat right half of the image: no corners there (paper Fig. 7, uneven distribution).
  f.left(cv::Rect(320, 0, 320, 400)).setTo(cv::Scalar(128));
  const FrameFeatures out = tracker.process(f);
  // Features only in columns 0..3 of the 8x5 grid, and the textured half is full.
  EXPECT_LE(out.stats.coverage, 0.5);
  EXPECT_GE(out.stats.coverage, 0.4);
  const FrameFeatures full =
      FeatureTracker(params_, calib_).process(frame(0, test::affine(kImage, 0, 0, 0)));
  EXPECT_GT(full.stats.coverage, 0.9);
}

TEST_F(TrackerTest, KeyframeByParallaxAndVelocity) {
  FeatureTracker tracker(params_, calib_);
  std::vector<bool> keyframes;
  FrameFeatures last;
  for (int k = 0; k < 9; ++k) {
    // 3 px per frame to the right: the parallax to the last keyframe reaches 10 px every 4th.
    last = tracker.process(frame(k, test::affine(kImage, 0, 3.0 * k, 0)));
    keyframes.push_back(last.stats.keyframe);
  }
  const std::vector<bool> expected = {true, false, false, false, true, false, false, false, true};
  EXPECT_EQ(keyframes, expected);
  int checked = 0;
  for (const FeatureObservation& f : last.features) {
    if (f.age < 2) continue;
    ++checked;
    EXPECT_NEAR(f.velocity_px_per_s.x(), 3.0 / 0.05, 3.0);  // 0.15 px of tracking error per frame
    EXPECT_NEAR(f.velocity_px_per_s.y(), 0.0, 3.0);
    EXPECT_NEAR(f.velocity_xy_per_s.x(), 3.0 / 0.05 / kFocalPx, 3.0 / kFocalPx);
  }
  EXPECT_GT(checked, 100);
}

TEST_F(TrackerTest, KeyframeWhenTracksAreLost) {
  params_.keyframe_min_tracks = 20;
  FeatureTracker tracker(params_, calib_);
  tracker.process(frame(0, test::affine(kImage, 0, 0, 0)));
  // A different texture: nothing can be tracked, so the frame must be a keyframe.
  StereoFrame other = frame(1, test::affine(kImage, 0, 0, 0));
  other.left = test::makeTexture(kImage, 99);
  const FrameFeatures f = tracker.process(other);
  EXPECT_LT(f.stats.tracked, 20);
  EXPECT_TRUE(f.stats.keyframe);
}

TEST_F(TrackerTest, SurvivesTexturelessFrames) {
  FeatureTracker tracker(params_, calib_);
  tracker.process(frame(0, test::affine(kImage, 0, 0, 0)));
  StereoFrame blank = frame(1, test::affine(kImage, 0, 0, 0));
  blank.left.setTo(cv::Scalar(0));
  blank.right.setTo(cv::Scalar(0));
  const FrameFeatures f = tracker.process(blank);
  EXPECT_EQ(f.stats.detected, 0);
  EXPECT_LT(f.features.size(), 10u);  // a flat image holds no KLT track
  EXPECT_LE(f.stats.coverage, 0.25);
  // Texture comes back: detection starts again with new ids.
  const FrameFeatures g = tracker.process(frame(2, test::affine(kImage, 0, 0, 0)));
  EXPECT_GT(g.stats.detected, 100);
}

TEST_F(TrackerTest, RejectsImagesOfTheWrongSize) {
  FeatureTracker tracker(params_, calib_);
  StereoFrame f = frame(0, test::affine(kImage, 0, 0, 0));
  cv::resize(f.right, f.right, cv::Size(320, 200));
  EXPECT_THROW(tracker.process(f), std::invalid_argument);
}

// A right camera of 4 % lower gain over a low-contrast texture (+-8 DN about 128, the helipad's
// apron): KLT has no brightness term, so the ~5 DN offset loses most matches; scaling the right
// image to the left's mean intensity restores them (stereo_equalize_gain).
TEST_F(TrackerTest, StereoGainEqualizationMatchesADimmerRightCamera) {
  cv::Mat low_contrast;
  texture_.convertTo(low_contrast, CV_8U, 16.0 / 255.0, 120.0);
  const cv::Matx23d A = test::affine(kImage, 0, 0, 0);
  const double disparity_px = 12.5;
  const cv::Matx23d A_right(A(0, 0), A(0, 1), A(0, 2) - disparity_px, A(1, 0), A(1, 1), A(1, 2));
  int matches[2] = {0, 0};
  for (bool equalize : {false, true}) {
    FrontendParams p = params_;
    p.stereo_equalize_gain = equalize;
    FeatureTracker tracker(p, calib_);
    StereoFrame f;
    f.t_ns = kT0Ns;
    f.left = test::warpView(low_contrast, A, kImage);
    test::warpView(low_contrast, A_right, kImage).convertTo(f.right, CV_8U, kDimmerRightGain);
    matches[equalize] = tracker.process(f).stats.stereo_matches;
  }
  std::printf("right gain %.2f: %d stereo matches, %d with the gain equalized\n", kDimmerRightGain,
              matches[0], matches[1]);
  EXPECT_GT(matches[1], 130);
  EXPECT_GT(matches[1], 2 * matches[0]);
}

// A disparity growing frame by frame (a descent) beyond what the pyramid reaches from infinity:
// stereo_seed: track starts each feature at its previous disparity and keeps matching it.
TEST_F(TrackerTest, StereoSeedFollowsAGrowingDisparity) {
  int last_matches[2] = {0, 0};
  for (bool seed : {false, true}) {
    FrontendParams p = params_;
    p.stereo_seed =
        seed ? FrontendParams::StereoSeed::kTrack : FrontendParams::StereoSeed::kInfinity;
    FeatureTracker tracker(p, calib_);
    for (int k = 0; k <= kSeedFrames; ++k) {
      last_matches[seed] = tracker.process(frame(k, test::affine(kImage, 0, 0, 0), 20.0 + 12.0 * k))
                               .stats.stereo_matches;
    }
  }
  std::printf("disparity %.0f px: %d stereo matches from infinity, %d seeded by the tracks\n",
              20.0 + 12.0 * kSeedFrames, last_matches[0], last_matches[1]);
  EXPECT_GT(last_matches[1], 100);
  EXPECT_GT(last_matches[1], 2 * last_matches[0]);
}

TEST(FrontendParams, LoadsKeysAndRejectsBadValues) {
  const Config ok = Config::fromString("max_features: 77\nmin_distance_px: 12\n", "test.yaml");
  const FrontendParams p = loadFrontendParams(ok.root());
  EXPECT_EQ(p.max_features, 77);
  EXPECT_EQ(p.min_distance_px, 12.0);
  EXPECT_NO_THROW(ok.checkAllKeysUsed());
  EXPECT_EQ(p.stereo_seed, FrontendParams::StereoSeed::kInfinity);
  EXPECT_FALSE(p.stereo_equalize_gain);
  const FrontendParams stereo = loadFrontendParams(
      Config::fromString("stereo_seed: track\nstereo_equalize_gain: true\n", "test.yaml").root());
  EXPECT_EQ(stereo.stereo_seed, FrontendParams::StereoSeed::kTrack);
  EXPECT_TRUE(stereo.stereo_equalize_gain);
  for (const char* bad :
       {"max_features: 0", "klt_window_px: 20", "quality_level: 1.5", "stereo_max_depth_m: 0.05",
        "max_features: many", "stereo_seed: zero", "stereo_equalize_gain: 2"}) {
    const Config c = Config::fromString(bad, "test.yaml");
    EXPECT_THROW(loadFrontendParams(c.root()), InputError) << bad;
  }
  try {
    loadFrontendParams(Config::fromString("\nklt_window_px: 20\n", "test.yaml").root());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "test.yaml");
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.field(), "klt_window_px");
  }
}

}  // namespace
}  // namespace hvio::frontend

namespace hvio::frontend {
namespace {

TEST(CornerDetector, FindsTheCornersOfGoodFeaturesToTrack) {
  const cv::Mat image = test::makeTexture(cv::Size(640, 400), 21);
  cv::Mat mask(image.size(), CV_8UC1, cv::Scalar(255));
  mask(cv::Rect(100, 100, 200, 100)).setTo(cv::Scalar(0));
  std::vector<cv::Point2f> expected;
  cv::goodFeaturesToTrack(image, expected, 120, 0.01, 25.0, mask);
  CornerDetector detector;
  std::vector<cv::Point2f> corners;
  for (int run = 0; run < 2; ++run) {  // the second run reuses the buffers
    detector.detect(image, mask, 120, 0.01, 25.0, &corners);
    ASSERT_EQ(corners.size(), expected.size());
    int same = 0;
    for (const cv::Point2f& c : corners) {
      EXPECT_NE(mask.at<uchar>(cv::Point(c)), 0);
      for (const cv::Point2f& e : expected) same += c == e ? 1 : 0;
    }
    // Same algorithm; only float rounding of OpenCV's scaled responses may swap near-ties.
    EXPECT_GE(same, static_cast<int>(0.95 * static_cast<double>(expected.size())));
  }
  for (size_t a = 0; a < corners.size(); ++a) {
    for (size_t b = a + 1; b < corners.size(); ++b) {
      EXPECT_GE(cv::norm(corners[a] - corners[b]), 25.0);
    }
  }
}

}  // namespace
}  // namespace hvio::frontend
