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

// Per file: 1-4 edits per mutant, so each of the 8 kinds of edit about 50 times, in about a
// second per test.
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
    // A strict format rejects most corruptions (measured 64-87 % with 4000 mutants per file);
    // at least a third, or the mutants would not be reaching the error paths.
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

// The ground truth is not part of the measurement stream: hvio eval reads it.
TEST_F(DamagedDataset, GroundTruthReadsOrIsRejected) {
  const std::string gt = data.file("state_groundtruth_estimate0/data.csv");
  const test::MutationOutcome outcome =
      test::mutateAndConsume(gt, 50, kMutants, [&] { readStateCsv(gt); });
  EXPECT_GT(outcome.rejected, outcome.read / 2);
}

}  // namespace
}  // namespace hvio
