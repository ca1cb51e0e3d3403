#include "eval/output_folder.h"

#include <filesystem>

#include "core/error.h"

namespace hvio::eval {
namespace fs = std::filesystem;

void checkReplaceableFolder(const std::string& dir, const std::string& field,
                            const std::function<bool(const std::string&)>& is_ours) {
  std::error_code ec;
  const fs::file_status status = fs::status(dir, ec);
  if (!fs::exists(status)) return;
  if (!fs::is_directory(status)) {
    throw InputError(dir, 0, field, "exists and is not a folder");
  }
  if (fs::is_empty(dir, ec) || is_ours(dir)) return;
  throw InputError(dir, 0, field,
                   "is a non-empty folder that is not an earlier output of this command: "
                   "refusing to replace it");
}

void writeFolderAtomically(const std::string& dir, const std::string& field,
                           const std::function<bool(const std::string&)>& is_ours,
                           const std::function<void(const std::string& tmp_dir)>& write) {
  checkReplaceableFolder(dir, field, is_ours);
  const fs::path target = fs::absolute(dir).lexically_normal();
  const fs::path partial = target.string() + ".partial";
  const fs::path previous = target.string() + ".previous";
  std::error_code ec;
  fs::create_directories(target.parent_path(), ec);
  fs::remove_all(partial, ec);
  if (!fs::create_directory(partial, ec) || ec) {
    throw InputError(dir, 0, field, "cannot create the output folder " + partial.string());
  }
  try {
    write(partial.string());
  } catch (...) {
    fs::remove_all(partial, ec);
    throw;
  }
  const bool replace = fs::exists(target);
  if (replace) {
    fs::remove_all(previous, ec);
    fs::rename(target, previous);
  }
  try {
    fs::rename(partial, target);
  } catch (...) {
    if (replace) fs::rename(previous, target, ec);
    fs::remove_all(partial, ec);
    throw;
  }
  if (replace) fs::remove_all(previous, ec);
}

}  // namespace hvio::eval
