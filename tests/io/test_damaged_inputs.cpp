// Damaged datasets: every file of an ASL folder, corrupted at random (tests/mutate.h), either
// still reads or is rejected with an InputError that names a file; a damaged image is skipped
// like a dropped frame. Another exception type, a crash or a hang fails.
#include <string>

#include <gtest/gtest.h>

#include "dataset_fixture.h"
#include "io/asl_files.h"
#include "io/asl_reader.h"
#include "mutate.h"

namespace hvio {
namespace {

// Per file: enough mutants that each of the 8 kinds of edit lands on the header, the first
// and a middle row several times, in about a second per test.
constexpr int kMutants = 150;

class DamagedDataset : public ::testing::Test {
 protected:
  // Reads every measurement; returns the frames skipped.
  size_t drain() const {
    const std::unique_ptr<DataSource> source = openAslDataset(data.root);
    while (source->next()) {
    }
    return source->skipped().total();
  }

  test::TempDir tmp;
  test::SmallDataset data{tmp / "seq"};
};

TEST_F(DamagedDataset, EveryFileReadsOrIsRejected) {
  uint64_t seed = 1;
  for (const char* file :
       {"cam0/data.csv", "cam1/data.csv", "cam0/sensor.yaml", "cam1/sensor.yaml", "imu0/data.csv",
        "imu0/sensor.yaml", "rtk0/data.csv", "rtk0/sensor.yaml"}) {
    const test::MutationOutcome outcome =
        test::mutateAndConsume(data.file(file), seed++, kMutants, [&] { drain(); });
    // Most corruptions of a strict format are errors: mutants that all read would not reach
    // the error paths.
    EXPECT_GT(outcome.rejected, outcome.read / 2) << file;
  }
  EXPECT_EQ(drain(), 0u);  // restored
}

// The reader skips an image it cannot decode (counted in skipped().unreadable_image) and
// goes on, as a dropped frame.
TEST_F(DamagedDataset, DamagedImageIsSkipped) {
  const std::string image = data.file("cam0/data/") + std::to_string(data.kT0Ns) + ".png";
  int skipped = 0;
  const test::MutationOutcome outcome =
      test::mutateAndConsume(image, 99, kMutants, [&] { skipped += static_cast<int>(drain()); });
  EXPECT_EQ(outcome.rejected, 0);
  EXPECT_GT(skipped, 0);
}

TEST_F(DamagedDataset, GroundTruthAndRtkFilesReadOrAreRejected) {
  const std::string gt = data.file("state_groundtruth_estimate0/data.csv");
  const std::string rtk = data.file("rtk0/data.csv");
  const test::MutationOutcome gt_outcome =
      test::mutateAndConsume(gt, 50, kMutants, [&] { readStateCsv(gt); });
  const test::MutationOutcome rtk_outcome =
      test::mutateAndConsume(rtk, 51, kMutants, [&] { readRtkCsv(rtk); });
  EXPECT_GT(gt_outcome.rejected, gt_outcome.read / 2);
  EXPECT_GT(rtk_outcome.rejected, rtk_outcome.read / 2);
}

}  // namespace
}  // namespace hvio
