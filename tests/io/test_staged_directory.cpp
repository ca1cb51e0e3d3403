#include <filesystem>

#include <gtest/gtest.h>

#include "io/staged_directory.h"
#include "test_utils.h"

namespace hvio {
namespace {
namespace fs = std::filesystem;

void writeOutput(const std::string& dir, const std::string& text) {
  StagedDirectory staged(dir, "run", "--out");
  test::writeText(staged.path() + "/result.txt", text);
  EXPECT_FALSE(fs::exists(dir + "/result.txt") && test::readText(dir + "/result.txt") == text)
      << "nothing may appear before commit()";
  staged.commit();
}

TEST(StagedDirectory, WritesAndReplacesItsOwnOutput) {
  test::TempDir tmp;
  writeOutput(tmp / "out", "first");
  EXPECT_EQ(test::readText(tmp / "out/result.txt"), "first");
  writeOutput(tmp / "out", "second");
  EXPECT_EQ(test::readText(tmp / "out/result.txt"), "second");
  EXPECT_FALSE(test::hasSiblingLeftovers(tmp / "out"));
}

TEST(StagedDirectory, UsesAnEmptyFolder) {
  test::TempDir tmp;
  fs::create_directories(tmp / "empty");
  writeOutput(tmp / "empty", "x");
  EXPECT_EQ(test::readText(tmp / "empty/result.txt"), "x");
}

TEST(StagedDirectory, NeverReplacesSomethingElse) {
  test::TempDir tmp;
  test::writeText(tmp / "mine/notes.txt", "keep");
  fs::create_directories(tmp / "mine/mav0");  // looks like a dataset, but hvio did not write it
  const InputError e = test::expectInputError([&] { writeOutput(tmp / "mine", "x"); });
  EXPECT_EQ(e.field(), "--out");
  EXPECT_EQ(test::readText(tmp / "mine/notes.txt"), "keep");
  // Another kind of hvio output is not replaceable either.
  writeOutput(tmp / "run", "x");
  EXPECT_THROW(StagedDirectory(tmp / "run", "dataset", "--out"), InputError);
  // A name the file system refuses (over NAME_MAX) is bad input, not a file-system error.
  const InputError too_long = test::expectInputError(
      [&] { StagedDirectory::checkReplaceable(tmp / std::string(5000, 'o'), "run", "--out"); });
  EXPECT_EQ(too_long.field(), "--out");
}

TEST(StagedDirectory, LeavesSimilarlyNamedFoldersAlone) {
  test::TempDir tmp;
  test::writeText(tmp / "out.partial/keep.txt", "keep");
  writeOutput(tmp / "out", "x");
  EXPECT_EQ(test::readText(tmp / "out.partial/keep.txt"), "keep");
}

TEST(StagedDirectory, AbandonedOutputLeavesNothing) {
  test::TempDir tmp;
  {
    StagedDirectory staged(tmp / "out", "run", "--out");
    test::writeText(staged.path() + "/half.txt", "half");
  }
  EXPECT_FALSE(fs::exists(tmp / "out"));
  EXPECT_FALSE(test::hasSiblingLeftovers(tmp / "out"));
}

TEST(StagedDirectory, BadTargets) {
  test::TempDir tmp;
  test::writeText(tmp / "file", "x");
  EXPECT_THROW(StagedDirectory::checkReplaceable(tmp / "file", "run", "--out"), InputError);
  EXPECT_THROW(StagedDirectory::checkReplaceable(tmp / "no/such/dir", "run", "--out"), InputError);
  EXPECT_THROW(StagedDirectory::checkReplaceable("", "run", "--out"), InputError);
}

TEST(StagedDirectory, PrepareInPlaceClearsOnlyItsOwnOutput) {
  test::TempDir tmp;
  StagedDirectory::prepareInPlace(tmp / "demo", "demo", "--out");
  test::writeText(tmp / "demo/old.txt", "old");
  StagedDirectory::prepareInPlace(tmp / "demo", "demo", "--out");
  EXPECT_FALSE(fs::exists(tmp / "demo/old.txt"));
  test::writeText(tmp / "user/file.txt", "keep");
  EXPECT_THROW(StagedDirectory::prepareInPlace(tmp / "user", "demo", "--out"), InputError);
  EXPECT_EQ(test::readText(tmp / "user/file.txt"), "keep");
}

}  // namespace
}  // namespace hvio
