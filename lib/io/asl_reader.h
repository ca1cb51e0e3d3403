// Streaming reader of ASL (EuRoC-style) folders, DESIGN §4.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "io/csv.h"
#include "io/data_source.h"

namespace hvio {

// Paths of the parts of an ASL folder.
struct AslLayout {
  explicit AslLayout(const std::string& dir);  // resolves DIR or DIR/mav0
  std::string mav0;
  std::string cam(int index) const { return mav0 + "/cam" + std::to_string(index); }
  std::string imu() const { return mav0 + "/imu0"; }
  std::string rtk() const { return mav0 + "/rtk0"; }
  std::string groundTruth() const { return mav0 + "/state_groundtruth_estimate0"; }
};

class AslDataset : public DataSource {
 public:
  explicit AslDataset(const std::string& dir);

  const Calibration& calibration() const override { return calibration_; }
  std::optional<Measurement> next() override;
  size_t numStereoFrames() const override { return frames_.size(); }
  const SkippedFrames& skipped() const override { return skipped_; }

  const AslLayout& layout() const { return layout_; }
  bool hasRtk() const { return calibration_.rtk.has_value(); }

 private:
  struct FrameEntry {
    int64_t t_ns;
    std::string left_path;
    std::string right_path;
  };

  void readImageLists();
  bool peekImu();
  std::optional<StereoFrame> loadFrame(const FrameEntry& entry);

  AslLayout layout_;
  Calibration calibration_;
  std::vector<FrameEntry> frames_;
  size_t next_frame_ = 0;
  std::vector<RtkSample> rtk_;
  size_t next_rtk_ = 0;
  CsvReader imu_reader_;
  std::optional<ImuSample> pending_imu_;
  bool imu_done_ = false;
  std::optional<int64_t> last_imu_t_ns_;
  SkippedFrames skipped_;
};

}  // namespace hvio
