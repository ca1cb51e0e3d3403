#include "io/asl_reader.h"

#include <filesystem>
#include <map>

#include <spdlog/spdlog.h>
#include <opencv2/imgcodecs.hpp>

#include "core/error.h"
#include "io/asl_files.h"
#include "io/sensor_yaml.h"

namespace hvio {
namespace fs = std::filesystem;

namespace {

struct ImageEntry {
  int64_t t_ns;
  std::string path;
};

std::vector<ImageEntry> readImageList(const std::string& cam_dir) {
  const std::string csv = cam_dir + "/data.csv";
  std::vector<ImageEntry> entries;
  forEachTimedRow(csv, [&](const CsvRow& row, int64_t t_ns) {
    row.expectColumns({"timestamp", "filename"});
    if (row.text(1).empty()) throw InputError(csv, row.line(), "column 2 (filename)", "empty");
    entries.push_back({t_ns, cam_dir + "/data/" + row.text(1)});
  });
  return entries;
}

}  // namespace

int64_t measurementTime(const Measurement& m) {
  return std::visit([](const auto& value) { return value.t_ns; }, m);
}

std::unique_ptr<DataSource> openAslDataset(const std::string& dir) {
  return std::make_unique<AslDataset>(dir);
}

AslLayout::AslLayout(const std::string& dir) {
  std::error_code error;  // a name the file system refuses is no folder
  if (!fs::is_directory(dir, error)) {
    throw InputError(dir, 0, "", error ? error.message() : "dataset folder does not exist");
  }
  if (fs::is_directory(fs::path(dir) / "mav0", error)) {
    mav0 = (fs::path(dir) / "mav0").string();
  } else if (fs::is_directory(fs::path(dir) / "cam0", error)) {
    mav0 = dir;
  } else {
    throw InputError(dir, 0, "", "not an ASL dataset: no mav0/ (or cam0/) folder");
  }
}

AslDataset::AslDataset(const std::string& dir)
    : layout_(dir), imu_reader_(layout_.imu() + "/data.csv") {
  calibration_.cam0 = readCameraSensorYaml(layout_.cam(0) + "/sensor.yaml");
  calibration_.cam1 = readCameraSensorYaml(layout_.cam(1) + "/sensor.yaml");
  calibration_.imu = readImuSensorYaml(layout_.imu() + "/sensor.yaml");
  if (fs::is_directory(layout_.rtk())) {
    calibration_.rtk = readRtkSensorYaml(layout_.rtk() + "/sensor.yaml");
    rtk_ = readRtkCsv(layout_.rtk() + "/data.csv");
  }
  readImageLists();
}

void AslDataset::readImageLists() {
  const std::vector<ImageEntry> left = readImageList(layout_.cam(0));
  std::map<int64_t, std::string> right;
  for (const ImageEntry& e : readImageList(layout_.cam(1))) right.emplace(e.t_ns, e.path);
  for (const ImageEntry& e : left) {
    const auto match = right.find(e.t_ns);
    if (match == right.end()) {
      ++skipped_.unmatched_left;
      continue;
    }
    // The error_code form: a name the file system refuses (too long, say) is a missing image.
    std::error_code left_error, right_error;
    if (!fs::is_regular_file(e.path, left_error) ||
        !fs::is_regular_file(match->second, right_error)) {
      spdlog::warn("{}: skipping frame {}: image file missing", layout_.mav0, e.t_ns);
      ++skipped_.missing_image;
      continue;
    }
    frames_.push_back({e.t_ns, e.path, match->second});
  }
  if (skipped_.unmatched_left > 0) {
    spdlog::warn("{}: skipping {} cam0 frames without a cam1 frame at the same timestamp",
                 layout_.mav0, skipped_.unmatched_left);
  }
  if (frames_.empty()) {
    throw InputError(layout_.cam(0) + "/data.csv", 0, "",
                     "no usable stereo frame (cam0 and cam1 share no timestamp with both images "
                     "present)");
  }
}

bool AslDataset::peekImu() {
  if (pending_imu_) return true;
  if (imu_done_) return false;
  CsvRow row;
  if (!imu_reader_.next(&row)) {
    imu_done_ = true;
    return false;
  }
  ImuSample sample = parseImuRow(row);
  // Strict, unlike reference files: two samples at one time are a zero preintegration step.
  if (last_imu_t_ns_) checkIncreasing(row, *last_imu_t_ns_, sample.t_ns);
  last_imu_t_ns_ = sample.t_ns;
  pending_imu_ = sample;
  return true;
}

std::optional<StereoFrame> AslDataset::loadFrame(const FrameEntry& entry) {
  StereoFrame frame;
  frame.t_ns = entry.t_ns;
  frame.left = cv::imread(entry.left_path, cv::IMREAD_GRAYSCALE);
  frame.right = cv::imread(entry.right_path, cv::IMREAD_GRAYSCALE);
  if (frame.left.empty() || frame.right.empty()) {
    spdlog::warn("{}: skipping frame {}: image unreadable", layout_.mav0, entry.t_ns);
    ++skipped_.unreadable_image;
    return std::nullopt;
  }
  return frame;
}

std::optional<Measurement> AslDataset::next() {
  while (true) {
    const bool has_imu = peekImu();
    const bool has_rtk = next_rtk_ < rtk_.size();
    const bool has_frame = next_frame_ < frames_.size();
    if (!has_imu && !has_rtk && !has_frame) return std::nullopt;
    const int64_t t_imu = has_imu ? pending_imu_->t_ns : INT64_MAX;
    const int64_t t_rtk = has_rtk ? rtk_[next_rtk_].t_ns : INT64_MAX;
    const int64_t t_frame = has_frame ? frames_[next_frame_].t_ns : INT64_MAX;
    if (has_imu && t_imu <= t_rtk && t_imu <= t_frame) {
      Measurement m = *pending_imu_;
      pending_imu_.reset();
      return m;
    }
    if (has_rtk && t_rtk <= t_frame) return Measurement(rtk_[next_rtk_++]);
    std::optional<StereoFrame> frame = loadFrame(frames_[next_frame_++]);
    if (frame) return Measurement(std::move(*frame));
  }
}

}  // namespace hvio
