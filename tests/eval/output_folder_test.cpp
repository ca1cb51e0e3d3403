#include "eval/output_folder.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/error.h"
#include "eval/fixture.h"

namespace hvio::eval {
namespace {
namespace fs = std::filesystem;

std::string contents(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

size_t entries(const std::string& dir) {
  return static_cast<size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

bool hasMetrics(const std::string& dir) { return fs::exists(dir + "/metrics.json"); }

// DIR/eval holding an earlier output: metrics.json and errors.csv saying "old".
std::string previousFolder() {
  const std::string dir = test::freshTestDir("hvio_out_") + "/eval";
  fs::create_directories(dir);
  std::ofstream(dir + "/metrics.json") << "old";
  std::ofstream(dir + "/errors.csv") << "old";
  return dir;
}

TEST(OutputFolder, AWriterThatFailsMidwayLeavesThePreviousFolderUntouched) {
  const std::string dir = previousFolder();
  EXPECT_THROW(writeFolderAtomically(dir, "--out", hasMetrics,
                                     [](const std::string& tmp) {
                                       std::ofstream(tmp + "/errors.csv") << "new";
                                       throw std::runtime_error("disk full");
                                     }),
               std::runtime_error);
  EXPECT_EQ(contents(dir + "/errors.csv"), "old");
  EXPECT_EQ(contents(dir + "/metrics.json"), "old");
  EXPECT_EQ(entries(dir), 2u);
  EXPECT_EQ(entries(fs::path(dir).parent_path().string()), 1u);  // no .partial, no .previous
}

TEST(OutputFolder, ThePreviousFolderIsReplacedAsAWhole) {
  const std::string dir = previousFolder();
  writeFolderAtomically(dir, "--out", hasMetrics, [](const std::string& tmp) {
    std::ofstream(tmp + "/metrics.json") << "new";
  });
  EXPECT_EQ(contents(dir + "/metrics.json"), "new");
  EXPECT_EQ(entries(dir), 1u);  // the old errors.csv went with its folder
  EXPECT_EQ(entries(fs::path(dir).parent_path().string()), 1u);
  // A folder that does not exist yet, parents included.
  const std::string fresh = fs::path(dir).parent_path().string() + "/a/b/eval";
  writeFolderAtomically(fresh, "--out", hasMetrics, [](const std::string& tmp) {
    std::ofstream(tmp + "/metrics.json") << "new";
  });
  EXPECT_EQ(contents(fresh + "/metrics.json"), "new");
}

TEST(OutputFolder, FilesAndOtherNonEmptyFoldersAreRefusedUntouched) {
  const std::string root = test::freshTestDir("hvio_out_");
  bool called = false;
  const auto write = [&](const std::string&) { called = true; };
  std::ofstream(root + "/a_file") << "mine";
  fs::create_directories(root + "/mine");
  std::ofstream(root + "/mine/notes.txt") << "mine";
  for (const std::string& dir : {root + "/a_file", root + "/mine"}) {
    try {
      writeFolderAtomically(dir, "--out", hasMetrics, write);
      FAIL() << "replaced " << dir;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), dir);
      EXPECT_EQ(e.field(), "--out");
    }
  }
  EXPECT_FALSE(called);
  EXPECT_EQ(contents(root + "/a_file"), "mine");
  EXPECT_EQ(contents(root + "/mine/notes.txt"), "mine");
  fs::create_directories(root + "/empty");
  writeFolderAtomically(root + "/empty", "--out", hasMetrics, write);
  EXPECT_TRUE(called);
}

}  // namespace
}  // namespace hvio::eval
