#include <filesystem>
#include <stdexcept>
#include <variant>

#include <gtest/gtest.h>

#include "core/error.h"
#include "dataset_fixture.h"
#include "io/asl_files.h"
#include "io/asl_reader.h"
#include "io/asl_writer.h"

namespace hvio {
namespace {

struct Counts {
  int imu = 0;
  int frames = 0;
  int rtk = 0;
};

Counts drain(DataSource& source) {
  Counts counts;
  int64_t previous_t_ns = 0;
  while (auto m = source.next()) {
    EXPECT_GE(measurementTime(*m), previous_t_ns) << "measurements must come in time order";
    previous_t_ns = measurementTime(*m);
    if (std::holds_alternative<ImuSample>(*m)) ++counts.imu;
    if (std::holds_alternative<StereoFrame>(*m)) ++counts.frames;
    if (std::holds_alternative<RtkSample>(*m)) ++counts.rtk;
  }
  return counts;
}

class AslDatasetTest : public ::testing::Test {
 protected:
  test::TempDir tmp;
  test::SmallDataset data{tmp / "seq"};
};

TEST_F(AslDatasetTest, RoundTripKeepsCalibration) {
  AslDataset dataset(data.root);
  const Calibration& c = dataset.calibration();
  const Calibration& e = data.calibration;
  EXPECT_LT((c.cam0.T_b_c.matrix() - e.cam0.T_b_c.matrix()).norm(), 1e-9);
  EXPECT_LT((c.cam1.T_b_c.matrix() - e.cam1.T_b_c.matrix()).norm(), 1e-9);
  EXPECT_EQ(c.cam0.model.width(), 64);
  EXPECT_EQ(c.cam0.model.height(), 40);
  EXPECT_LT((c.cam0.model.intrinsics() - e.cam0.model.intrinsics()).norm(), 1e-9);
  EXPECT_LT((c.cam0.model.distortion() - e.cam0.model.distortion()).norm(), 1e-12);
  EXPECT_EQ(c.cam0.model.distortionModel(), DistortionModel::kRadTan);
  EXPECT_DOUBLE_EQ(c.imu.gyro_noise_density, e.imu.gyro_noise_density);
  ASSERT_TRUE(c.rtk.has_value());
  EXPECT_LT((c.rtk->p_b_antenna - e.rtk->p_b_antenna).norm(), 1e-12);
}

TEST_F(AslDatasetTest, StreamsEverythingInTimeOrder) {
  AslDataset dataset(data.root);
  EXPECT_EQ(dataset.numStereoFrames(), 6u);
  const Counts counts = drain(dataset);
  EXPECT_EQ(counts.imu, 51);
  EXPECT_EQ(counts.frames, 6);
  EXPECT_EQ(counts.rtk, 3);
  EXPECT_EQ(dataset.skipped().total(), 0u);
}

TEST_F(AslDatasetTest, ImageAndImuValuesSurvive) {
  AslDataset dataset(data.root);
  auto m = dataset.next();
  ASSERT_TRUE(m && std::holds_alternative<ImuSample>(*m));
  const auto& imu = std::get<ImuSample>(*m);
  EXPECT_EQ(imu.t_ns, test::SmallDataset::kT0Ns);
  EXPECT_DOUBLE_EQ(imu.a_b_mps2.z(), 9.81);
  while ((m = dataset.next()) && !std::holds_alternative<StereoFrame>(*m)) {
  }
  ASSERT_TRUE(m);
  const auto& frame = std::get<StereoFrame>(*m);
  EXPECT_EQ(frame.left.type(), CV_8UC1);
  EXPECT_EQ(frame.left.cols, 64);
  EXPECT_EQ(frame.right.rows, 40);
}

TEST_F(AslDatasetTest, GroundTruthAndRtkFilesRoundTrip) {
  const StateTrajectory gt = readStateCsv(data.file("state_groundtruth_estimate0/data.csv"));
  ASSERT_EQ(gt.states.size(), 51u);
  EXPECT_TRUE(gt.has_velocity);
  EXPECT_NEAR(gt.states.back().p_w_b.z(), 0.05, 1e-12);
  const std::vector<RtkSample> rtk = readRtkCsv(data.file("rtk0/data.csv"));
  ASSERT_EQ(rtk.size(), 3u);
  EXPECT_NEAR(rtk[1].latitude_deg, 22.5 + 2e-6, 1e-12);
  EXPECT_EQ(rtk[1].fix, 4);
}

TEST_F(AslDatasetTest, AcceptsMav0FolderItself) {
  AslDataset dataset(data.root + "/mav0");
  EXPECT_EQ(dataset.numStereoFrames(), 6u);
}

TEST_F(AslDatasetTest, MissingImageIsSkippedAndCounted) {
  std::filesystem::remove(
      data.file("cam1/data/" + std::to_string(test::SmallDataset::kT0Ns + 50'000'000) + ".png"));
  AslDataset dataset(data.root);
  EXPECT_EQ(dataset.numStereoFrames(), 5u);
  EXPECT_EQ(dataset.skipped().missing_image, 1u);
  EXPECT_EQ(drain(dataset).frames, 5);
}

// A file name the file system refuses (over NAME_MAX) is a missing image, not an error of the
// file system (found by tests/fuzz: fuzz_asl_csv).
TEST_F(AslDatasetTest, ImageNameTooLongIsAMissingImage) {
  std::string csv = test::readText(data.file("cam0/data.csv"));
  const std::string name = std::to_string(test::SmallDataset::kT0Ns) + ".png";
  csv.replace(csv.find(name), name.size(), std::string(5000, 'x') + ".png");
  test::writeText(data.file("cam0/data.csv"), csv);
  AslDataset dataset(data.root);
  EXPECT_EQ(dataset.skipped().missing_image, 1u);
  EXPECT_EQ(drain(dataset).frames, 5);
  EXPECT_THROW(AslDataset(std::string(5000, 'd')), InputError);
}

TEST_F(AslDatasetTest, UnreadableImageIsSkippedAndCounted) {
  test::writeText(data.file("cam0/data/" + std::to_string(test::SmallDataset::kT0Ns) + ".png"),
                  "not a png");
  AslDataset dataset(data.root);
  EXPECT_EQ(drain(dataset).frames, 5);
  EXPECT_EQ(dataset.skipped().unreadable_image, 1u);
}

TEST_F(AslDatasetTest, LeftFrameWithoutRightIsSkipped) {
  // Real EuRoC sequences (MH_04, V2_03) list more cam0 than cam1 frames.
  std::string csv = test::readText(data.file("cam1/data.csv"));
  const std::string first = std::to_string(test::SmallDataset::kT0Ns);
  csv.erase(csv.find(first), csv.find('\n', csv.find(first)) - csv.find(first) + 1);
  test::writeText(data.file("cam1/data.csv"), csv);
  AslDataset dataset(data.root);
  EXPECT_EQ(dataset.numStereoFrames(), 5u);
  EXPECT_EQ(dataset.skipped().unmatched_left, 1u);
}

TEST_F(AslDatasetTest, NoUsableStereoFrameIsAnError) {
  test::writeText(data.file("cam1/data.csv"), "#timestamp [ns],filename\n42,42.png\n");
  EXPECT_THROW(AslDataset dataset(data.root), InputError);
}

TEST_F(AslDatasetTest, ReadsRealEurocConventions) {
  // EuRoC files: '%YAML:1.0' first line (written by AslWriter too), CRLF line ends, units in the
  // CSV header and a space after each comma.
  std::string imu = test::readText(data.file("imu0/data.csv"));
  std::string crlf;
  for (char c : imu) {
    if (c == '\n') {
      crlf += "\r\n";
    } else if (c == ',') {
      crlf += ", ";
    } else {
      crlf += c;
    }
  }
  test::writeText(data.file("imu0/data.csv"), crlf);
  ASSERT_EQ(test::readText(data.file("cam0/sensor.yaml")).rfind("%YAML:1.0", 0), 0u);
  AslDataset dataset(data.root);
  EXPECT_EQ(drain(dataset).imu, 51);
}

TEST_F(AslDatasetTest, RejectsNonIncreasingImuTimestamps) {
  std::string imu = test::readText(data.file("imu0/data.csv"));
  const std::string t1 =
      std::to_string(test::SmallDataset::kT0Ns + test::SmallDataset::kImuPeriodNs);
  imu.replace(imu.find(t1), t1.size(), std::to_string(test::SmallDataset::kT0Ns));
  test::writeText(data.file("imu0/data.csv"), imu);
  AslDataset dataset(data.root);
  {
    const InputError e = test::expectInputError([&] { drain(dataset); });
    EXPECT_EQ(e.line(), 3);
    EXPECT_NE(std::string(e.what()).find("imu0/data.csv"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("does not increase"), std::string::npos);
  }
}

TEST_F(AslDatasetTest, MissingFolderAndFilesAreErrors) {
  EXPECT_THROW(AslDataset(tmp / "nope"), InputError);
  EXPECT_THROW(AslDataset(tmp.path()), InputError);  // exists, but no mav0/
  std::filesystem::remove(data.file("imu0/data.csv"));
  {
    const InputError e = test::expectInputError([&] { AslDataset dataset(data.root); });
    EXPECT_NE(std::string(e.what()).find("imu0/data.csv: cannot open"), std::string::npos);
  }
}

TEST_F(AslDatasetTest, WriterRefusesToReplaceSomethingElse) {
  test::writeText(tmp / "precious/file.txt", "keep me");
  EXPECT_THROW(AslWriter(tmp / "precious", data.calibration), InputError);
  EXPECT_TRUE(std::filesystem::exists(tmp / "precious/file.txt"));
}

TEST_F(AslDatasetTest, UnfinishedWriterLeavesNothing) {
  { AslWriter writer(tmp / "partial", data.calibration); }
  EXPECT_FALSE(std::filesystem::exists(tmp / "partial"));
  EXPECT_FALSE(test::hasSiblingLeftovers(tmp / "partial"));
}

TEST_F(AslDatasetTest, RootFilesAreWrittenBesideMav0AndOnlyThere) {
  {
    AslWriter writer(tmp / "notes", data.calibration);
    writer.addRootFile("made_by.yaml", "tool: test\n");
    for (const std::string& bad :
         {std::string(), std::string(".hvio-dataset"), std::string("mav0"),
          std::string("mav0/cam0/x.yaml"), std::string("../x.yaml"), std::string("a\0b", 3)}) {
      EXPECT_THROW(writer.addRootFile(bad, "x"), std::invalid_argument) << bad;
    }
    writer.finish();
  }
  EXPECT_EQ(test::readText(tmp / "notes/made_by.yaml"), "tool: test\n");
  EXPECT_FALSE(std::filesystem::exists(tmp / "x.yaml"));
}

TEST(AslFiles, TumTimestampsAreExactSeconds) {
  test::TempDir tmp;
  std::vector<NavState> states(2);
  states[0].t_ns = 1'600'000'007'950'000'000;  // as a double in seconds this is ...950000286
  states[0].p_w_b = Vec3(1.0, -2.0, 0.5);
  states[0].q_w_b = Quat(0.5, 0.5, -0.5, 0.5);
  states[1].t_ns = 1'600'000'008'000'000'001;
  writeTum(tmp / "t.tum", states);
  const std::string text = test::readText(tmp / "t.tum");
  // TUM as evo reads it: seconds with 9 decimals, then x y z qx qy qz qw.
  EXPECT_NE(text.find("\n1600000007.950000000 1.000000000 -2.000000000 0.500000000 0.500000000 "
                      "-0.500000000 0.500000000 0.500000000\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("\n1600000008.000000001 "), std::string::npos) << text;
  const StateTrajectory back = readTum(tmp / "t.tum");
  ASSERT_EQ(back.states.size(), 2u);
  EXPECT_EQ(back.states[0].t_ns, states[0].t_ns);
  EXPECT_EQ(back.states[1].t_ns, states[1].t_ns);
  EXPECT_LT((back.states[0].p_w_b - states[0].p_w_b).norm(), 1e-9);
  EXPECT_LT(back.states[0].q_w_b.angularDistance(states[0].q_w_b), 1e-9);
  test::writeText(tmp / "bad.tum", "1.5x 0 0 0 0 0 0 1\n");
  EXPECT_EQ(test::expectInputError([&] { readTum(tmp / "bad.tum"); }).field(), "column 1 (t)");
}

TEST(AslFiles, StateCsvWithPosesOnly) {
  test::TempDir tmp;
  test::writeText(tmp / "gt.csv",
                  "#timestamp,x,y,z,qw,qx,qy,qz\n10,1,2,3,1,0,0,0\n20,1,2,3,1,0,0,0\n");
  const StateTrajectory t = readStateCsv(tmp / "gt.csv");
  EXPECT_EQ(t.states.size(), 2u);
  EXPECT_FALSE(t.has_velocity);
}

// Reference files (state csv, TUM, RTK) keep the first of rows at one time; decreasing times
// are an error naming the file and line.
TEST(AslFiles, ReferenceReadersKeepTheFirstOfRepeatedTimes) {
  test::TempDir tmp;
  test::writeText(tmp / "gt.csv", "10,1,0,0,1,0,0,0\n10,2,0,0,1,0,0,0\n20,3,0,0,1,0,0,0\n");
  const StateTrajectory csv = readStateCsv(tmp / "gt.csv");
  ASSERT_EQ(csv.states.size(), 2u);
  EXPECT_EQ(csv.states[0].p_w_b.x(), 1.0);
  test::writeText(tmp / "gt.tum", "1.0 1 0 0 0 0 0 1\n1.0 2 0 0 0 0 0 1\n2.0 3 0 0 0 0 0 1\n");
  const StateTrajectory tum = readTum(tmp / "gt.tum");
  ASSERT_EQ(tum.states.size(), 2u);
  EXPECT_EQ(tum.states[0].p_w_b.x(), 1.0);
  EXPECT_EQ(tum.states[1].t_ns, 2'000'000'000);
  test::writeText(tmp / "rtk.csv",
                  "#h\n10,22.5,113.9,10,4,0.01,0.01,0.02\n10,22.6,113.9,10,4,0.01,0.01,0.02\n");
  const std::vector<RtkSample> rtk = readRtkCsv(tmp / "rtk.csv");
  ASSERT_EQ(rtk.size(), 1u);
  EXPECT_EQ(rtk[0].latitude_deg, 22.5);

  test::writeText(tmp / "back.csv", "10,1,0,0,1,0,0,0\n20,1,0,0,1,0,0,0\n15,1,0,0,1,0,0,0\n");
  test::writeText(tmp / "back.tum", "2.0 1 0 0 0 0 0 1\n1.0 1 0 0 0 0 0 1\n");
  test::writeText(tmp / "back_rtk.csv",
                  "20,22.5,113.9,10,4,0.01,0.01,0.02\n10,22.5,113.9,10,4,0.01,0.01,0.02\n");
  const auto expectDecreasing = [&](const std::string& name, int line, const auto& read) {
    const InputError e = test::expectInputError([&] { read(tmp / name); });
    EXPECT_EQ(e.file(), tmp / name);
    EXPECT_EQ(e.line(), line) << name;
    EXPECT_EQ(e.field(), "column 1 (timestamp)") << name;
  };
  expectDecreasing("back.csv", 3, readStateCsv);
  expectDecreasing("back.tum", 2, readTum);
  expectDecreasing("back_rtk.csv", 2, readRtkCsv);
}

TEST(AslFiles, BadRowsNameFileLineAndColumn) {
  test::TempDir tmp;
  test::writeText(tmp / "gt.csv", "#h\n10,1,2,3,1,0,0,0\n20,1,2\n");
  {
    const InputError e = test::expectInputError([&] { readStateCsv(tmp / "gt.csv"); });
    EXPECT_EQ(e.file(), tmp / "gt.csv");
    EXPECT_EQ(e.line(), 3);
  }
  test::writeText(tmp / "rtk.csv", "#h\n10,22.5,113.9,10,4,0.01,0.01,nan\n");
  {
    const InputError e = test::expectInputError([&] { readRtkCsv(tmp / "rtk.csv"); });
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.field(), "column 8 (std_up)");
  }
  test::writeText(tmp / "q.csv", "10,1,2,3,0,0,0,0\n");
  EXPECT_THROW(readStateCsv(tmp / "q.csv"), InputError);
  test::writeText(tmp / "q.csv", "10,1,2,3,0.9,0,0,0\n");  // norm 0.9: not a rotation
  EXPECT_THROW(readStateCsv(tmp / "q.csv"), InputError);
  test::writeText(tmp / "w.csv", "10,1,2,3,1,0,0,0,0,0,0,0\n");  // 12 columns: neither 11 nor 17
  EXPECT_THROW(readStateCsv(tmp / "w.csv"), InputError);
}

}  // namespace
}  // namespace hvio
