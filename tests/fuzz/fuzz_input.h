// libFuzzer targets for every reader of user files (tests/fuzz/README.md). A reader may accept an
// input or reject it with an InputError; anything else (another exception, a crash, a sanitizer
// report, a hang) is a finding. The readers take paths, so each input is written to a file in a
// folder of the process's own.
#pragma once

#include <stdlib.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <spdlog/spdlog.h>

namespace hvio::fuzz {

// The readers' warnings (skipped rows and frames) would be most of the run's time.
inline const bool kQuiet = (spdlog::set_level(spdlog::level::off), true);

// The process's own temporary folder, made on first use.
inline const std::filesystem::path& workDir() {
  static const std::filesystem::path dir = [] {
    std::string pattern = (std::filesystem::temp_directory_path() / "hvio-fuzz-XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw std::runtime_error("cannot create a temporary folder");
    return std::filesystem::path(pattern);
  }();
  return dir;
}

inline void writeBytes(const std::filesystem::path& path, const uint8_t* data, size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

// The input as a file of the given name in workDir().
inline std::filesystem::path inputFile(const std::string& name, const uint8_t* data, size_t size) {
  const std::filesystem::path path = workDir() / name;
  writeBytes(path, data, size);
  return path;
}

// A copy of tests/fuzz/asl_template (3 stereo frames, 0.12 s of IMU, RTK and ground truth) in
// workDir()/dataset, made on first use; HVIO_FUZZ_TEMPLATE is its path (set by CMake).
inline std::filesystem::path templateDataset() {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path copy = workDir() / "dataset";
    std::filesystem::copy(HVIO_FUZZ_TEMPLATE, copy, std::filesystem::copy_options::recursive);
    return copy;
  }();
  return dir;
}

// Replaces the template's file `relative` (under mav0) by the input until destroyed.
class ReplacedFile {
 public:
  ReplacedFile(const std::string& relative, const uint8_t* data, size_t size)
      : path_(templateDataset() / "mav0" / relative), saved_(path_.string() + ".saved") {
    std::filesystem::copy_file(path_, saved_, std::filesystem::copy_options::overwrite_existing);
    writeBytes(path_, data, size);
  }
  ~ReplacedFile() { std::filesystem::rename(saved_, path_); }
  ReplacedFile(const ReplacedFile&) = delete;
  ReplacedFile& operator=(const ReplacedFile&) = delete;

 private:
  std::filesystem::path path_;
  std::filesystem::path saved_;
};

}  // namespace hvio::fuzz
