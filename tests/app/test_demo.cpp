// The README's first command ends in `hvio demo`: the whole loop must work from a fresh folder.
#include <filesystem>

#include <gtest/gtest.h>

#include "cli_runner.h"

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
}

}  // namespace
}  // namespace hvio
