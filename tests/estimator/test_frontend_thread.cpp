// The front-end thread: the same features and states as the inline front end, the source's
// order, errors rethrown in order, and no hang when the consumer stops early.
#include <gtest/gtest.h>

#include <stdexcept>

#include "core/error.h"
#include "estimator/estimator_params.h"
#include "estimator/frontend_thread.h"
#include "estimator/pipeline.h"
#include "estimator/tiny_dataset.h"
#include "test_utils.h"

namespace hvio::estimator {
namespace {

EstimatorParams defaultParams() {
  return loadEstimatorParams(Config::fromFile("configs/sim_downward.yaml", {}));
}

// Replays a list of measurements; throws InputError instead of the measurement at fail_at.
class ListSource : public DataSource {
 public:
  ListSource(Calibration calib, std::vector<Measurement> list, size_t fail_at)
      : calib_(std::move(calib)), list_(std::move(list)), fail_at_(fail_at) {}
  const Calibration& calibration() const override { return calib_; }
  std::optional<Measurement> next() override {
    if (next_ == fail_at_) throw InputError("list", static_cast<int>(next_), "row", "bad row");
    if (next_ == list_.size()) return std::nullopt;
    return list_[next_++];
  }
  size_t numStereoFrames() const override { return 0; }
  const SkippedFrames& skipped() const override { return skipped_; }

 private:
  Calibration calib_;
  std::vector<Measurement> list_;
  size_t fail_at_;
  size_t next_ = 0;
  SkippedFrames skipped_;
};

class FrontendThreadTest : public ::testing::Test {
 protected:
  void SetUp() override { test::writeTinyDataset(dataset(), 1.0); }
  std::string dataset() const { return tmp_ / "data"; }

  // Every measurement of the dataset.
  std::vector<Measurement> readAll() const {
    std::unique_ptr<DataSource> source = openAslDataset(dataset());
    std::vector<Measurement> all;
    while (std::optional<Measurement> m = source->next()) all.push_back(std::move(*m));
    return all;
  }

  test::TempDir tmp_;
};

TEST_F(FrontendThreadTest, GivesTheInlineFrontEndsFeaturesAndStates) {
  const EstimatorParams params = defaultParams();
  std::unique_ptr<DataSource> source = openAslDataset(dataset());
  const Calibration calib = source->calibration();
  frontend::FeatureTracker inline_tracker(params.frontend, calib);
  Pipeline inline_pipeline(params, calib);
  Pipeline threaded_pipeline(params, calib);

  const std::vector<Measurement> all = readAll();
  FrontendThread thread(source.get(), params.frontend, calib, {});
  size_t frames = 0;
  for (const Measurement& expected : all) {
    std::optional<TrackedMeasurement> m = thread.next();
    ASSERT_TRUE(m);
    EXPECT_EQ(std::visit([](const auto& x) { return x.t_ns; }, *m), measurementTime(expected));
    if (const auto* frame = std::get_if<StereoFrame>(&expected)) {
      ++frames;
      const auto* tracked = std::get_if<frontend::FrameFeatures>(&*m);
      ASSERT_NE(tracked, nullptr);
      const frontend::FrameFeatures features = inline_tracker.process(*frame);
      ASSERT_EQ(tracked->features.size(), features.features.size());
      for (size_t k = 0; k < features.features.size(); ++k) {
        EXPECT_EQ(tracked->features[k].id, features.features[k].id);
        EXPECT_EQ(tracked->features[k].uv_px, features.features[k].uv_px);
        EXPECT_EQ(tracked->features[k].right.has_value(), features.features[k].right.has_value());
      }
      EXPECT_EQ(tracked->stats.keyframe, features.stats.keyframe);
    } else {
      EXPECT_FALSE(std::holds_alternative<frontend::FrameFeatures>(*m));
    }
    inline_pipeline.process(expected);
    threaded_pipeline.process(std::move(*m));
  }
  EXPECT_FALSE(thread.next());
  EXPECT_FALSE(thread.next());  // the end stays the end
  EXPECT_GT(frames, 10u);
  EXPECT_GT(thread.timingMs().at("frontend"), 0.0);
  EXPECT_GT(thread.timingMs().at("read"), 0.0);

  inline_pipeline.finish();
  threaded_pipeline.finish();
  const auto& a = inline_pipeline.record().trajectory;
  const auto& b = threaded_pipeline.record().trajectory;
  ASSERT_EQ(a.size(), frames);
  ASSERT_EQ(b.size(), a.size());
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].t_ns, b[k].t_ns);
    EXPECT_EQ(a[k].p_w_b, b[k].p_w_b) << k;
    EXPECT_EQ(a[k].q_w_b.coeffs(), b[k].q_w_b.coeffs()) << k;
  }
}

TEST_F(FrontendThreadTest, RethrowsTheSourcesErrorAfterTheMeasurementsBeforeIt) {
  const EstimatorParams params = defaultParams();
  const std::vector<Measurement> all = readAll();
  const Calibration calib = openAslDataset(dataset())->calibration();
  ListSource source(calib, all, 25);
  FrontendThread thread(&source, params.frontend, calib, {});
  for (size_t k = 0; k < 25; ++k) ASSERT_TRUE(thread.next()) << k;
  const InputError error = test::expectInputError([&] { thread.next(); });
  EXPECT_EQ(error.file(), "list");
  EXPECT_EQ(error.line(), 25);
}

TEST_F(FrontendThreadTest, RethrowsTheFrameChecksError) {
  const EstimatorParams params = defaultParams();
  std::unique_ptr<DataSource> source = openAslDataset(dataset());
  int checked = 0;
  FrontendThread thread(source.get(), params.frontend, source->calibration(),
                        [&](const StereoFrame&) {
                          if (++checked == 3) throw std::runtime_error("third frame");
                        });
  size_t frames = 0;
  try {
    while (std::optional<TrackedMeasurement> m = thread.next()) {
      frames += std::holds_alternative<frontend::FrameFeatures>(*m) ? 1 : 0;
    }
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "third frame");
  }
  EXPECT_EQ(frames, 2u);
}

TEST_F(FrontendThreadTest, StopsWhenTheConsumerLeavesWithAFullQueue) {
  const EstimatorParams params = defaultParams();
  std::unique_ptr<DataSource> source = openAslDataset(dataset());
  {
    // Capacity 2: the worker blocks on the full queue until the destructor wakes it.
    FrontendThread thread(source.get(), params.frontend, source->calibration(), {}, 2);
    ASSERT_TRUE(thread.next());
  }
  // The worker read at most capacity + 2 measurements (one taken, two queued, one blocked).
  size_t left = 0;
  while (source->next()) ++left;
  EXPECT_GE(left, readAll().size() - 4);
}

}  // namespace
}  // namespace hvio::estimator
