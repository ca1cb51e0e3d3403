// The README's first command ends in `hvio demo`: the whole loop must work from a fresh folder.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "cli_runner.h"
#include "io/csv.h"

namespace hvio {
namespace {

TEST(Demo, SimulatesRunsBothSystemsAndPrintsTheComparison) {
  test::TempDir tmp;
  // 8 s: the rest on the ground, the climb and the start of the hover (keeps the test short).
  const test::CliResult r =
      test::runHvio("demo --out " + (tmp / "demo") + " --duration 8 --no-plots");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("| vertical_takeoff | baseline | ok |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| vertical_takeoff | paper | ok |"), std::string::npos) << r.out;
  for (const char* file :
       {"configs/paper.yaml", "configs/baseline.yaml", "configs/sim/vertical_takeoff.yaml",
        "vertical_takeoff/mav0/cam0/data.csv", "compare/compare.md", "compare/compare.csv"}) {
    EXPECT_TRUE(std::filesystem::exists(tmp / ("demo/" + std::string(file)))) << file;
  }
  // The back end's columns of features.csv: the paper's deviations and the whitened residuals
  // of every solve, from the first solve on.
  CsvReader features(tmp / "demo/compare/runs/vertical_takeoff__paper/features.csv");
  CsvRow row;
  int solves = 0;
  while (features.next(&row)) {
    if (row.text(10).empty()) continue;
    ++solves;
    const double stereo_px = row.number(11, "sigma_stereo_px");
    EXPECT_GE(stereo_px, 0.5);  // the floor (estimator.backend.min_sigma_px)
    EXPECT_GE(row.number(12, "sigma_stereo_p90_px"), stereo_px);
    const double temporal_px = row.number(13, "sigma_temporal_px");
    EXPECT_GE(temporal_px, 0.5);
    EXPECT_GE(row.number(14, "sigma_temporal_p90_px"), temporal_px);
    const double whitened = row.number(15, "whitened_median");
    EXPECT_GT(whitened, 0.0);
    EXPECT_GE(row.number(16, "whitened_p90"), whitened);
    EXPECT_GE(row.integer(17, "outliers_removed"), 0);
    EXPECT_GE(row.integer(18, "features_removed"), 0);
  }
  EXPECT_GT(solves, 0);  // the paper initializes at 1 m, late in these 8 s
}

}  // namespace
}  // namespace hvio
