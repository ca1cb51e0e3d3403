#include "eval/trajectory.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "eval/fixture.h"
#include "test_utils.h"

namespace hvio::eval {
namespace {
namespace fs = std::filesystem;

std::string writeFile(const hvio::test::TempDir& tmp, const std::string& name,
                      const std::string& text) {
  std::string path = tmp / name;
  std::ofstream(path) << text;
  return path;
}

void expectInputError(const std::string& path, int line, const std::string& field_part) {
  try {
    readTrajectoryFile(path);
    FAIL() << "expected InputError for " << path;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(e.field().find(field_part), std::string::npos) << e.what();
  }
}

TEST(TrajectoryFile, TumInSecondsKeepsEveryNanosecond) {
  const hvio::test::TempDir tmp;
  const std::string path = writeFile(tmp, "tum_s.txt",
                                     "# timestamp tx ty tz qx qy qz qw\n"
                                     "1403636579.763555584 1 2 3 0 0 0 1\n"
                                     "1403636579.813555584 1.5 2 3 0 0 0.7071067811865476 "
                                     "0.7071067811865476\n");
  const TrajectoryFile f = readTrajectoryFile(path);
  EXPECT_EQ(f.format, TrajectoryFormat::kTum);
  EXPECT_EQ(f.time_unit, TimeUnit::kSeconds);
  ASSERT_EQ(f.trajectory.size(), 2u);
  EXPECT_EQ(f.trajectory.t_ns[0], 1403636579763555584);
  EXPECT_EQ(f.trajectory.t_ns[1], 1403636579813555584);
  EXPECT_TRUE(f.trajectory.p_w_b[1].isApprox(Vec3(1.5, 2, 3)));
  // qx qy qz qw order: a 90 deg yaw.
  EXPECT_NEAR(f.trajectory.q_w_b[1].z(), std::sqrt(0.5), 1e-12);
  EXPECT_FALSE(f.trajectory.hasVelocity());
}

TEST(TrajectoryFile, TumInNanosecondsIsDetected) {
  const hvio::test::TempDir tmp;
  const TrajectoryFile f = readTrajectoryFile(writeFile(tmp, "tum_ns.txt",
                                                        "1000000000000 0 0 0 0 0 0 1\n"
                                                        "1000050000000 0 0 0 0 0 0 1\n"
                                                        "1000100000000 0 0 0 0 0 0 1\n"));
  EXPECT_EQ(f.time_unit, TimeUnit::kNanoseconds);
  EXPECT_EQ(f.trajectory.t_ns[2], 1000100000000);
}

TEST(TrajectoryFile, AslCsvInNanosecondsWithVelocity) {
  const hvio::test::TempDir tmp;
  const TrajectoryFile f =
      readTrajectoryFile(writeFile(tmp, "asl_ns.csv",
                                   "#timestamp [ns],p_x,p_y,p_z,q_w,q_x,q_y,q_z,v_x,v_y,v_z\n"
                                   "1000000000000000, 1, 2, 3, 1, 0, 0, 0, 0.1, 0.2, 0.3\n"
                                   "1000000005000000, 1, 2, 3, 0, 1, 0, 0, 0.1, 0.2, 0.3\n"));
  EXPECT_EQ(f.format, TrajectoryFormat::kAslCsv);
  EXPECT_EQ(f.time_unit, TimeUnit::kNanoseconds);
  ASSERT_TRUE(f.trajectory.hasVelocity());
  EXPECT_TRUE(f.trajectory.v_w_b[1].isApprox(Vec3(0.1, 0.2, 0.3)));
  EXPECT_NEAR(f.trajectory.q_w_b[1].x(), 1.0, 1e-12);  // w x y z order
}

TEST(TrajectoryFile, AslCsvInSecondsIsDetected) {
  const hvio::test::TempDir tmp;
  const TrajectoryFile f = readTrajectoryFile(writeFile(tmp, "asl_s.csv",
                                                        "12.00,0,0,0,1,0,0,0\n"
                                                        "12.05,0,0,0,1,0,0,0\n"
                                                        "12.10,0,0,0,1,0,0,0\n"));
  EXPECT_EQ(f.time_unit, TimeUnit::kSeconds);
  EXPECT_EQ(f.trajectory.t_ns[1], 12050000000);
}

TEST(TrajectoryFile, NonFiniteRowNamesLineAndColumn) {
  const hvio::test::TempDir tmp;
  expectInputError(writeFile(tmp, "nan.txt", "1.0 0 0 0 0 0 0 1\n2.0 0 nan 0 0 0 0 1\n"), 2,
                   "column 3");
}

TEST(TrajectoryFile, EmptyAndHeaderOnlyFilesAreErrors) {
  const hvio::test::TempDir tmp;
  expectInputError(writeFile(tmp, "empty.txt", ""), 0, "");
  expectInputError(writeFile(tmp, "header.csv", "#timestamp [ns],p_x\n\n"), 0, "");
}

TEST(TrajectoryFile, MissingFileIsAnError) {
  const hvio::test::TempDir tmp;
  expectInputError(tmp / "does_not_exist.txt", 0, "");
}

TEST(TrajectoryFile, TimeMustNotDecrease) {
  const hvio::test::TempDir tmp;
  expectInputError(writeFile(tmp, "back.txt", "2.0 0 0 0 0 0 0 1\n1.0 0 0 0 0 0 0 1\n"), 2,
                   "timestamp");
  expectInputError(
      writeFile(tmp, "back.csv", "10,0,0,0,1,0,0,0\n10,0,0,0,1,0,0,0\n5,0,0,0,1,0,0,0\n"), 3,
      "timestamp");
}

// TUM RGB-D writes 0.1 ms: rows repeat a time. The first row at a time is kept, and the repeats do
// not count as steps of the time unit (a median step of 0 would read nanoseconds as seconds).
TEST(TrajectoryFile, RepeatedTimesKeepTheFirstRow) {
  const hvio::test::TempDir tmp;
  const TrajectoryFile tum = readTrajectoryFile(writeFile(tmp, "repeat.txt",
                                                          "1.0000 1 0 0 0 0 0 1\n"
                                                          "1.0000 2 0 0 0 0 0 1\n"
                                                          "1.0500 3 0 0 0 0 0 1\n"
                                                          "1.0500 4 0 0 0 0 0 1\n"
                                                          "1.1000 5 0 0 0 0 0 1\n"));
  ASSERT_EQ(tum.trajectory.size(), 3u);
  EXPECT_EQ(tum.time_unit, TimeUnit::kSeconds);
  EXPECT_EQ(tum.trajectory.t_ns[1], 1'050'000'000);
  EXPECT_EQ(tum.trajectory.p_w_b[0].x(), 1.0);
  EXPECT_EQ(tum.trajectory.p_w_b[1].x(), 3.0);
  const TrajectoryFile ns = readTrajectoryFile(writeFile(tmp, "repeat_ns.csv",
                                                         "1000000000000,1,0,0,1,0,0,0\n"
                                                         "1000000000000,2,0,0,1,0,0,0\n"
                                                         "1000000000000,3,0,0,1,0,0,0\n"
                                                         "1000050000000,4,0,0,1,0,0,0\n"));
  EXPECT_EQ(ns.time_unit, TimeUnit::kNanoseconds);
  ASSERT_EQ(ns.trajectory.size(), 2u);
  EXPECT_EQ(ns.trajectory.p_w_b[0].x(), 1.0);
  const TrajectoryFile one = readTrajectoryFile(writeFile(tmp, "one_time.txt",
                                                          "5.0 1 0 0 0 0 0 1\n"
                                                          "5.0 2 0 0 0 0 0 1\n"));
  EXPECT_EQ(one.time_unit, TimeUnit::kSeconds);
  ASSERT_EQ(one.trajectory.size(), 1u);
}

TEST(TrajectoryFile, BadQuaternionAndColumnCounts) {
  const hvio::test::TempDir tmp;
  expectInputError(writeFile(tmp, "quat.txt", "1.0 0 0 0 0 0 0 3\n"), 1, "qx");
  expectInputError(writeFile(tmp, "tum7.txt", "1.0 0 0 0 0 0 1\n"), 1, "");
  expectInputError(writeFile(tmp, "asl9.csv", "1,0,0,0,1,0,0,0,5\n"), 1, "");
  expectInputError(writeFile(tmp, "ragged.csv", "1,0,0,0,1,0,0,0\n2,0,0,0,1,0,0,0,1,1,1\n"), 2, "");
}

TEST(ParseSeconds, ExactDecimalsRoundingAndErrors) {
  EXPECT_EQ(parseSecondsToNs("12.5", "f", 1, "t"), 12500000000);
  EXPECT_EQ(parseSecondsToNs("-0.25", "f", 1, "t"), -250000000);
  EXPECT_EQ(parseSecondsToNs("1.0000000005", "f", 1, "t"), 1000000001);
  EXPECT_EQ(parseSecondsToNs("1e-3", "f", 1, "t"), 1000000);
  EXPECT_EQ(parseSecondsToNs("7", "f", 1, "t"), 7000000000);
  EXPECT_THROW(parseSecondsToNs("abc", "f", 1, "t"), InputError);
  EXPECT_THROW(parseSecondsToNs("1.2.3", "f", 1, "t"), InputError);
  EXPECT_THROW(parseSecondsToNs("", "f", 1, "t"), InputError);
}

TEST(Bracket, ExactInsideOutsideAndGap) {
  const std::vector<int64_t> t = {100, 200, 300, 1000};
  Bracket b;
  ASSERT_EQ(findBracket(t, 200, 150, &b), Lookup::kFound);
  EXPECT_EQ(b.i0, 1u);
  EXPECT_EQ(b.i1, 1u);
  ASSERT_EQ(findBracket(t, 225, 150, &b), Lookup::kFound);
  EXPECT_EQ(b.i0, 1u);
  EXPECT_EQ(b.i1, 2u);
  EXPECT_DOUBLE_EQ(b.alpha, 0.25);
  EXPECT_EQ(findBracket(t, 99, 150, &b), Lookup::kOutside);
  EXPECT_EQ(findBracket(t, 1001, 150, &b), Lookup::kOutside);
  EXPECT_EQ(findBracket(t, 500, 150, &b), Lookup::kGap);  // 300..1000 is 700 apart
  // The samples at the ends of a gap are still used as they are.
  EXPECT_EQ(findBracket(t, 1000, 150, &b), Lookup::kFound);
  EXPECT_EQ(findBracket({}, 5, 150, &b), Lookup::kOutside);
}

TEST(Bracket, LinearPositionAndSlerpAttitude) {
  const Bracket b{0, 1, 0.25};
  EXPECT_TRUE(
      interpolate(std::vector<Vec3>{Vec3(0, 0, 0), Vec3(4, -8, 2)}, b).isApprox(Vec3(1, -2, 0.5)));
  const std::vector<Quat> q = {Quat(Eigen::AngleAxisd(0.0, Vec3::UnitZ())),
                               Quat(Eigen::AngleAxisd(0.4, Vec3::UnitZ()))};
  EXPECT_TRUE(interpolate(q, b).isApprox(Quat(Eigen::AngleAxisd(0.1, Vec3::UnitZ())), 1e-12));
  // The other sign of the same rotation still interpolates the short way.
  const std::vector<Quat> flipped = {q[0], Quat(-q[1].coeffs())};
  EXPECT_TRUE(interpolate(flipped, b)
                  .toRotationMatrix()
                  .isApprox(Eigen::AngleAxisd(0.1, Vec3::UnitZ()).matrix(), 1e-12));
}

}  // namespace
}  // namespace hvio::eval
