#include "io/staged_directory.h"

#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "core/error.h"

namespace hvio {
namespace fs = std::filesystem;
namespace {

std::string markerName(const std::string& kind) { return ".hvio-" + kind; }

void writeMarker(const fs::path& dir, const std::string& kind) {
  std::ofstream marker(dir / markerName(kind));
  marker << "written by hvio; a later hvio " << kind << " output may replace this folder\n";
  if (!marker) throw std::runtime_error("cannot write the marker in " + dir.string());
}

// A new folder next to dir whose name starts with dir's and ends in a unique suffix.
std::string makeSibling(const std::string& dir, const std::string& tag) {
  std::string pattern = fs::absolute(dir).lexically_normal().string();
  while (pattern.size() > 1 && pattern.back() == '/') pattern.pop_back();
  pattern += "." + tag + "-XXXXXX";
  if (!mkdtemp(pattern.data())) throw std::runtime_error("cannot create " + pattern);
  return pattern;
}

}  // namespace

void StagedDirectory::checkReplaceable(const std::string& dir, const std::string& kind,
                                       const std::string& field) {
  if (dir.empty()) throw InputError(field, 0, field, "empty path");
  const fs::path path(dir);
  std::error_code error;  // a name the file system refuses (too long, say) is bad input
  const bool exists = fs::exists(path, error);
  if (error) throw InputError(dir, 0, field, error.message());
  if (!exists) {
    const fs::path parent = fs::absolute(path).lexically_normal().parent_path();
    if (!fs::is_directory(parent)) {
      throw InputError(dir, 0, field, "parent folder '" + parent.string() + "' does not exist");
    }
    return;
  }
  if (!fs::is_directory(path)) throw InputError(dir, 0, field, "exists and is not a folder");
  if (fs::is_empty(path) || fs::exists(path / markerName(kind))) return;
  throw InputError(dir, 0, field,
                   "exists and is not an hvio " + kind + " output (no " + markerName(kind) +
                       "); refusing to replace it");
}

void StagedDirectory::prepareInPlace(const std::string& dir, const std::string& kind,
                                     const std::string& field) {
  checkReplaceable(dir, kind, field);
  fs::remove_all(dir);
  fs::create_directories(dir);
  writeMarker(dir, kind);
}

StagedDirectory::StagedDirectory(std::string dir, std::string kind, const std::string& field)
    : dir_(std::move(dir)), kind_(std::move(kind)) {
  checkReplaceable(dir_, kind_, field);
  staging_ = makeSibling(dir_, "partial");
}

StagedDirectory::~StagedDirectory() {
  if (!committed_) {
    std::error_code ignored;
    fs::remove_all(staging_, ignored);
  }
}

void StagedDirectory::commit() {
  writeMarker(staging_, kind_);
  std::string old;
  if (fs::exists(dir_)) {
    old = makeSibling(dir_, "old");
    fs::remove(old);  // mkdtemp only reserved the unique name
    fs::rename(dir_, old);
  }
  fs::rename(staging_, dir_);
  committed_ = true;
  if (!old.empty()) fs::remove_all(old);
}

}  // namespace hvio
