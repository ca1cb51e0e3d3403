// Writes an ASL folder (DESIGN §4) through a StagedDirectory: nothing appears under <dir> until
// finish(), and only an empty folder or a dataset hvio wrote (marker .hvio-dataset) is replaced.
#pragma once

#include <string>
#include <vector>

#include "core/calibration.h"
#include "core/measurements.h"
#include "io/staged_directory.h"

namespace hvio {

class AslWriter {
 public:
  // Throws InputError if dir exists and may not be replaced.
  AslWriter(const std::string& dir, const Calibration& calibration);
  AslWriter(const AslWriter&) = delete;
  AslWriter& operator=(const AslWriter&) = delete;

  void addImu(const ImuSample& sample) { imu_.push_back(sample); }
  void addRtk(const RtkSample& sample) { rtk_.push_back(sample); }
  void addGroundTruth(const NavState& state) { ground_truth_.push_back(state); }
  // Writes both PNGs now (images are not kept in memory).
  void addStereoFrame(const StereoFrame& frame);
  // Writes a text file beside mav0/ now, e.g. how the data was made. std::invalid_argument
  // unless name is a plain file name (no folder, not hidden, not mav0).
  void addRootFile(const std::string& name, const std::string& text);

  // Writes the CSV files and moves the folder into place.
  void finish();

 private:
  StagedDirectory staged_;
  std::string dir_;
  bool has_rtk_ = false;
  std::vector<int64_t> frame_t_ns_;
  std::vector<ImuSample> imu_;
  std::vector<RtkSample> rtk_;
  std::vector<NavState> ground_truth_;
};

// Writes an ASL folder holding only mav0/rtk0 (data.csv, sensor.yaml with the comment), whole or
// not at all and with AslWriter's rule for replacing dir: e.g. an imported NMEA log.
void writeRtkDataset(const std::string& dir, const RtkCalibration& calibration,
                     const std::vector<RtkSample>& samples, const std::string& comment);

}  // namespace hvio
