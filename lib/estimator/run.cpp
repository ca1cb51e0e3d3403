#include "estimator/run.h"

#include <chrono>

#include <spdlog/spdlog.h>

#include "core/error.h"
#include "estimator/frontend_thread.h"
#include "estimator/pipeline.h"
#include "estimator/run_outputs.h"
#include "io/asl_reader.h"

namespace hvio::estimator {

namespace {

// The front end needs images of the calibrated size; a mismatch is bad input, not a crash.
void checkFrameSize(const StereoFrame& frame, const Calibration& calib, const AslLayout& layout) {
  const cv::Mat* images[2] = {&frame.left, &frame.right};
  const CameraModel* models[2] = {&calib.cam0.model, &calib.cam1.model};
  for (int cam = 0; cam < 2; ++cam) {
    if (images[cam]->cols == models[cam]->width() && images[cam]->rows == models[cam]->height()) {
      continue;
    }
    throw InputError(
        layout.cam(cam) + "/sensor.yaml", 0, "resolution",
        "is " + std::to_string(models[cam]->width()) + "x" + std::to_string(models[cam]->height()) +
            " but the image at t = " + std::to_string(frame.t_ns) + " ns is " +
            std::to_string(images[cam]->cols) + "x" + std::to_string(images[cam]->rows));
  }
}

// The body frame is the IMU frame (DESIGN §5): samples are used as they are.
void checkImuIsBody(const Calibration& calib, const AslLayout& layout) {
  const SE3& T = calib.imu.T_b_s;
  if (T.translation().norm() > 1e-9 || T.quat().angularDistance(Quat::Identity()) > 1e-9) {
    throw InputError(layout.imu() + "/sensor.yaml", 0, "T_BS",
                     "must be the identity: the body frame is the IMU frame");
  }
}

}  // namespace

RunSummary runEstimator(const RunOptions& options, const ProgressFn& progress) {
  const auto start = std::chrono::steady_clock::now();
  const Config config = Config::fromFile(options.config_file, options.overrides);
  const EstimatorParams params = loadEstimatorParams(config);
  config.checkAllKeysUsed();
  checkRunDirectory(options.out_dir);
  const AslLayout layout(options.dataset_dir);
  std::unique_ptr<DataSource> source = openAslDataset(options.dataset_dir);
  checkImuIsBody(source->calibration(), layout);

  Pipeline pipeline(params, source->calibration());
  RunRecord& record = pipeline.record();
  const size_t total = source->numStereoFrames();
  size_t frames = 0;
  {
    const Calibration& calib = source->calibration();
    FrontendThread tracking(source.get(), params.frontend, calib, [&](const StereoFrame& frame) {
      checkFrameSize(frame, calib, layout);
    });
    while (std::optional<TrackedMeasurement> m = tracking.next()) {
      const bool frame = std::holds_alternative<frontend::FrameFeatures>(*m);
      pipeline.process(std::move(*m));
      if (frame) {
        ++frames;
        if (progress) progress(frames, total);
      }
    }
    // The worker's stages overlap the others: the stage times add up to more than the wall time.
    for (const auto& [stage, ms] : tracking.timingMs()) record.timing_ms[stage] += ms;
  }
  pipeline.finish();
  if (record.counts.imu_samples == 0) {
    throw InputError(layout.imu() + "/data.csv", 0, "",
                     "no IMU samples: the estimator needs the IMU");
  }
  if (source->skipped().total() > 0) {
    spdlog::warn("{}: skipped {} stereo frames (missing {}, unreadable {}, unmatched {})",
                 options.dataset_dir, source->skipped().total(), source->skipped().missing_image,
                 source->skipped().unreadable_image, source->skipped().unmatched_left);
  }

  RunInfo info;
  info.dataset = options.dataset_dir;
  info.config_file = options.config_file;
  info.overrides = options.overrides;
  // Output writing is not part of wall_s: run.json is written with it.
  info.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  writeRunDirectory(options.out_dir, record, info, config);
  RunSummary summary;
  summary.frames = frames;
  summary.trajectory_rows = record.trajectory.size();
  summary.wall_s = info.wall_s;
  summary.real_time_factor = realTimeFactor(record, info.wall_s);
  return summary;
}

}  // namespace hvio::estimator
