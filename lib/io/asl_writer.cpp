#include "io/asl_writer.h"

#include <filesystem>
#include <stdexcept>

#include <spdlog/spdlog.h>
#include <opencv2/imgcodecs.hpp>

#include "core/error.h"
#include "io/asl_files.h"
#include "io/atomic_file.h"
#include "io/sensor_yaml.h"

namespace hvio {
namespace fs = std::filesystem;

AslWriter::AslWriter(const std::string& dir, const Calibration& calibration)
    : staged_(dir, "dataset", "--out"), dir_(dir), has_rtk_(calibration.rtk.has_value()) {
  const fs::path mav0 = fs::path(staged_.path()) / "mav0";
  for (const char* cam : {"cam0", "cam1"}) fs::create_directories(mav0 / cam / "data");
  fs::create_directories(mav0 / "imu0");
  fs::create_directories(mav0 / "state_groundtruth_estimate0");
  writeCameraSensorYaml((mav0 / "cam0" / "sensor.yaml").string(), calibration.cam0, "left camera");
  writeCameraSensorYaml((mav0 / "cam1" / "sensor.yaml").string(), calibration.cam1, "right camera");
  writeImuSensorYaml((mav0 / "imu0" / "sensor.yaml").string(), calibration.imu, "IMU");
  if (has_rtk_) {
    fs::create_directories(mav0 / "rtk0");
    writeRtkSensorYaml((mav0 / "rtk0" / "sensor.yaml").string(), *calibration.rtk, "RTK antenna");
  }
}

void AslWriter::addStereoFrame(const StereoFrame& frame) {
  if (!frame_t_ns_.empty() && frame.t_ns <= frame_t_ns_.back()) {
    throw std::invalid_argument("stereo frames must be added in increasing time");
  }
  const std::string name = std::to_string(frame.t_ns) + ".png";
  const fs::path mav0 = fs::path(staged_.path()) / "mav0";
  if (!cv::imwrite((mav0 / "cam0" / "data" / name).string(), frame.left) ||
      !cv::imwrite((mav0 / "cam1" / "data" / name).string(), frame.right)) {
    throw std::runtime_error("cannot write image " + name + " under " + staged_.path());
  }
  frame_t_ns_.push_back(frame.t_ns);
}

void AslWriter::addRootFile(const std::string& name, const std::string& text) {
  if (name.empty() || name[0] == '.' || name == "mav0" ||
      name.find_first_of(std::string("/\0", 2)) != std::string::npos) {
    throw std::invalid_argument("not a plain file name: '" + name + "'");
  }
  writeFileAtomically((fs::path(staged_.path()) / name).string(),
                      [&](std::ostream& out) { out << text; });
}

void AslWriter::finish() {
  const fs::path mav0 = fs::path(staged_.path()) / "mav0";
  for (const char* cam : {"cam0", "cam1"}) {
    writeFileAtomically((mav0 / cam / "data.csv").string(), [&](std::ostream& out) {
      out << "#timestamp [ns],filename\n";
      for (int64_t t_ns : frame_t_ns_) out << t_ns << ',' << t_ns << ".png\n";
    });
  }
  writeImuCsv((mav0 / "imu0" / "data.csv").string(), imu_);
  writeStateCsv((mav0 / "state_groundtruth_estimate0" / "data.csv").string(), ground_truth_);
  if (has_rtk_) writeRtkCsv((mav0 / "rtk0" / "data.csv").string(), rtk_);
  staged_.commit();
  spdlog::info("wrote {} ({} stereo frames, {} IMU samples, {} RTK samples)", dir_,
               frame_t_ns_.size(), imu_.size(), rtk_.size());
}

void writeRtkDataset(const std::string& dir, const RtkCalibration& calibration,
                     const std::vector<RtkSample>& samples, const std::string& comment) {
  StagedDirectory staged(dir, "dataset", "--out");
  const fs::path rtk0 = fs::path(staged.path()) / "mav0" / "rtk0";
  fs::create_directories(rtk0);
  writeRtkSensorYaml((rtk0 / "sensor.yaml").string(), calibration, comment);
  writeRtkCsv((rtk0 / "data.csv").string(), samples);
  staged.commit();
  spdlog::info("wrote {} ({} RTK samples)", dir, samples.size());
}

}  // namespace hvio
