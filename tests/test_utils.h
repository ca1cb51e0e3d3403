// Shared test helpers: one central-difference Jacobian for every analytic Jacobian check, and a
// self-removing temporary folder.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <Eigen/Core>

#include "core/error.h"

namespace hvio::test {

// d f(x) / d x by central differences; f maps an Eigen vector to an Eigen vector.
template <typename Fn, typename X>
Eigen::MatrixXd numericJacobian(const Fn& f, const X& x, double h = 1e-6) {
  const Eigen::VectorXd f0 = f(x);
  Eigen::MatrixXd J(f0.size(), x.size());
  for (int i = 0; i < x.size(); ++i) {
    X xp = x;
    X xm = x;
    xp[i] += h;
    xm[i] -= h;
    J.col(i) = (Eigen::VectorXd(f(xp)) - Eigen::VectorXd(f(xm))) / (2.0 * h);
  }
  return J;
}

// Runs fn, which must throw InputError, and returns the error for inspection.
template <typename Fn>
InputError expectInputError(Fn&& fn) {
  try {
    fn();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "expected an InputError";
  return InputError("", 0, "", "no error");
}

class TempDir {
 public:
  TempDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "hvio_test_XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::string& path() const { return path_; }
  std::string operator/(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

// True if anything named "<name of path>.<suffix>" (a staging or set-aside folder of a
// StagedDirectory) is left beside path.
inline bool hasSiblingLeftovers(const std::string& path) {
  const std::filesystem::path p(path);
  const std::string prefix = p.filename().string() + ".";
  for (const auto& entry : std::filesystem::directory_iterator(p.parent_path())) {
    if (entry.path().filename().string().rfind(prefix, 0) == 0) return true;
  }
  return false;
}

inline void writeText(const std::string& path, const std::string& text) {
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::ofstream out(path, std::ios::binary);
  out << text;
}

inline std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace hvio::test
