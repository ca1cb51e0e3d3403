// What the estimator consumes: measurements in time order from some dataset.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <variant>

#include "core/calibration.h"
#include "core/measurements.h"

namespace hvio {

using Measurement = std::variant<ImuSample, StereoFrame, RtkSample>;

int64_t measurementTime(const Measurement& m);

// Frames a source passed over, with the reason; reported by `hvio run`.
struct SkippedFrames {
  size_t missing_image = 0;     // listed in data.csv, file absent
  size_t unreadable_image = 0;  // present but not a decodable 8-bit image
  size_t unmatched_left = 0;    // cam0 frame without a cam1 frame at the same timestamp
  size_t total() const { return missing_image + unreadable_image + unmatched_left; }
};

class DataSource {
 public:
  virtual ~DataSource() = default;

  virtual const Calibration& calibration() const = 0;
  // The next measurement in time order (at equal times: IMU, then RTK, then the frame), or
  // nullopt at the end. Images are decoded only when their frame is returned.
  virtual std::optional<Measurement> next() = 0;
  // Stereo frames that next() will try to return in all (for progress).
  virtual size_t numStereoFrames() const = 0;
  virtual const SkippedFrames& skipped() const = 0;
};

// Opens an ASL folder: DIR containing mav0/, or mav0 itself. Throws InputError.
std::unique_ptr<DataSource> openAslDataset(const std::string& dir);

}  // namespace hvio
