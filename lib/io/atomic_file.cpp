#include "io/atomic_file.h"

#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace hvio {

void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  const std::string tmp = path + ".tmp";
  try {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot create " + tmp);
    write(out);
    out.flush();
    if (!out) throw std::runtime_error("failed writing " + tmp);
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw;
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace hvio
