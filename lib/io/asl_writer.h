// Writes an ASL folder (DESIGN §4). Everything goes to "<dir>.partial" and is renamed to <dir>
// by finish(), so a crash or an error never leaves a half-written dataset under <dir>.
#pragma once

#include <string>
#include <vector>

#include "core/calibration.h"
#include "core/measurements.h"

namespace hvio {

class AslWriter {
 public:
  // Throws InputError if dir exists and is not an ASL folder (an existing one is replaced at
  // finish()).
  AslWriter(std::string dir, const Calibration& calibration);
  ~AslWriter();
  AslWriter(const AslWriter&) = delete;
  AslWriter& operator=(const AslWriter&) = delete;

  void addImu(const ImuSample& sample) { imu_.push_back(sample); }
  void addRtk(const RtkSample& sample) { rtk_.push_back(sample); }
  void addGroundTruth(const NavState& state) { ground_truth_.push_back(state); }
  // Writes both PNGs now (images are not kept in memory).
  void addStereoFrame(const StereoFrame& frame);

  // Writes the CSV files and moves the folder into place.
  void finish();

 private:
  std::string dir_;
  std::string partial_;
  bool has_rtk_ = false;
  bool finished_ = false;
  std::vector<int64_t> frame_t_ns_;
  std::vector<ImuSample> imu_;
  std::vector<RtkSample> rtk_;
  std::vector<NavState> ground_truth_;
};

}  // namespace hvio
