// The hvio binary's exit codes for eval and compare: 0 success, 2 bad input or usage, 1 for a
// comparison with a failed run.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_runner.h"
#include "eval/fixture.h"
#include "test_utils.h"

namespace hvio::eval {
namespace {
namespace fs = std::filesystem;

// tmp holding the fixture dataset and run.
std::string fixtureDir(const hvio::test::TempDir& tmp) {
  test::writeFixture(tmp.path());
  return tmp.path();
}

int hvio(const std::vector<std::string>& args) { return hvio::test::runHvio(args).exit_code; }

TEST(Cli, EvalSucceedsAndWritesItsFiles) {
  const hvio::test::TempDir tmp;
  const std::string dir = fixtureDir(tmp);
  EXPECT_EQ(hvio({"eval", "--dataset", dir + "/dataset", "--run", dir + "/run", "--no-plots",
                  "--frame", "ned", "--out", dir + "/out"}),
            0);
  EXPECT_TRUE(fs::exists(dir + "/out/metrics.json"));
  EXPECT_FALSE(fs::exists(dir + "/out/trajectory_top.png"));
}

TEST(Cli, EvalBadInputExitsTwo) {
  const hvio::test::TempDir tmp;
  const std::string dir = fixtureDir(tmp);
  EXPECT_EQ(hvio({"eval", "--reference", dir + "/nope.tum", "--estimate", dir + "/run/x.tum"}), 2);
  EXPECT_EQ(hvio({"eval", "--dataset", dir + "/dataset", "--run", dir + "/run", "--no-plots",
                  "--init-window", "5:3"}),
            2);
  EXPECT_EQ(hvio({"eval", "--dataset", dir + "/dataset", "--run", dir + "/run", "--frame", "xyz"}),
            2);
  EXPECT_EQ(hvio({"eval", "--dataset", dir + "/dataset", "--reference", dir + "/a.tum"}), 2);
}

// A figure format plot.py does not draw is exit 2 naming it, from eval and from compare (before
// any run), and so is a format given twice.
TEST(Cli, UnknownPlotFormatExitsTwoNamingIt) {
  const hvio::test::TempDir tmp;
  const std::string dir = fixtureDir(tmp);
  const hvio::test::CliResult eval = hvio::test::runHvio(
      {"eval", "--dataset", dir + "/dataset", "--run", dir + "/run", "--plot-format", "png,bmp"});
  EXPECT_EQ(eval.exit_code, 2);
  EXPECT_NE(eval.err.find("--plot-format: bmp"), std::string::npos) << eval.err;
  EXPECT_FALSE(fs::exists(dir + "/run/eval"));
  std::ofstream(dir + "/a.yaml") << "estimator: {}\n";
  const hvio::test::CliResult compare =
      hvio::test::runHvio({"compare", "--dataset", dir + "/dataset", "--config", dir + "/a.yaml",
                           "--out", dir + "/cmp", "--plot-format", "svg,svg"});
  EXPECT_EQ(compare.exit_code, 2);
  EXPECT_NE(compare.err.find("format 'svg' given twice"), std::string::npos) << compare.err;
  EXPECT_FALSE(fs::exists(dir + "/cmp"));
}

TEST(Cli, CompareWithAFailingRunExitsOneAndWritesTheTable) {
  const hvio::test::TempDir tmp;
  // On a dataset without images `hvio run` fails whatever its state of completion.
  const std::string dir = fixtureDir(tmp);
  std::ofstream(dir + "/a.yaml") << "estimator: {}\n";
  EXPECT_EQ(hvio({"compare", "--dataset", dir + "/dataset", "--config", dir + "/a.yaml", "--out",
                  dir + "/cmp", "--no-plots"}),
            1);
  // The row says how the run failed, with the run's own message (hvio run --error-file).
  std::stringstream csv;
  csv << std::ifstream(dir + "/cmp/compare.csv").rdbuf();
  EXPECT_NE(csv.str().find("hvio run exited with 2: " + dir + "/dataset"), std::string::npos)
      << csv.str();
  EXPECT_EQ(hvio({"compare", "--dataset", dir + "/dataset", "--config", dir + "/missing.yaml",
                  "--out", dir + "/cmp"}),
            2);
  EXPECT_EQ(hvio({"compare", "--dataset", dir + "/dataset", "--config", dir + "/a.yaml", "--out",
                  dir + "/cmp", "--jobs", "0"}),
            2);
}

// Sweeps are checked as `hvio run` checks its config, before any run: exit 2 for an unknown
// key, a value of the wrong type or no value.
TEST(Cli, CompareRefusesABadSweepBeforeAnyRun) {
  const hvio::test::TempDir tmp;
  const std::string dir = fixtureDir(tmp);
  std::ofstream(dir + "/a.yaml") << "estimator: {}\n";
  const auto compare = [&](const std::string& sweep) {
    return hvio({"compare", "--dataset", dir + "/dataset", "--config", dir + "/a.yaml", "--out",
                 dir + "/cmp", "--no-plots", "--sweep", sweep});
  };
  EXPECT_EQ(compare("estimator.init.no_such_key=1,2"), 2);
  EXPECT_EQ(compare("estimator.init.start_height_m=0.5,high"), 2);
  EXPECT_EQ(compare("estimator.init.start_height_m="), 2);
  EXPECT_FALSE(fs::exists(dir + "/cmp"));
  // A good sweep runs (and fails here: the fixture has no images) under the swept names.
  EXPECT_EQ(compare("estimator.init.start_height_m=0.5,2"), 1);
  std::stringstream csv;
  csv << std::ifstream(dir + "/cmp/compare.csv").rdbuf();
  EXPECT_NE(csv.str().find("\ndataset,a@estimator.init.start_height_m=2,failed,"),
            std::string::npos)
      << csv.str();
}

// Planned, collected and resumed from the command line: each run a line of jobs.txt; a folder
// that is not a compare output, --resume alone or a run setting beside --collect is exit 2.
TEST(Cli, ComparePlanCollectAndResume) {
  const hvio::test::TempDir tmp;
  const std::string dir = fixtureDir(tmp);
  std::ofstream(dir + "/a.yaml") << "estimator: {}\n";
  const hvio::test::CliResult plan =
      hvio::test::runHvio({"compare", "--dataset", dir + "/dataset", "--config", dir + "/a.yaml",
                           "--out", dir + "/cmp", "--no-plots", "--plan-only"});
  EXPECT_EQ(plan.exit_code, 0) << plan.err;
  EXPECT_NE(plan.out.find("jobs: " + dir + "/cmp/jobs.txt (1 runs"), std::string::npos) << plan.out;
  EXPECT_TRUE(fs::exists(dir + "/cmp/plan.json"));
  EXPECT_FALSE(fs::exists(dir + "/cmp/compare.csv"));
  // Nothing has run: the table says so, and the collect is a failure (exit 1).
  const hvio::test::CliResult collect = hvio::test::runHvio({"compare", "--collect", dir + "/cmp"});
  EXPECT_EQ(collect.exit_code, 1);
  EXPECT_NE(collect.out.find("- dataset / a: not run"), std::string::npos) << collect.out;
  // Resumed, the run fails (the fixture has no images) and says how.
  EXPECT_EQ(hvio({"compare", "--collect", dir + "/cmp", "--resume", "--jobs", "1"}), 1);
  std::stringstream csv;
  csv << std::ifstream(dir + "/cmp/compare.csv").rdbuf();
  EXPECT_NE(csv.str().find("hvio run exited with 2"), std::string::npos) << csv.str();

  EXPECT_EQ(hvio({"compare", "--collect", dir}), 2);
  EXPECT_EQ(hvio({"compare", "--collect", dir + "/missing"}), 2);
  EXPECT_EQ(hvio({"compare", "--collect", dir + "/cmp", "--dataset", dir + "/dataset"}), 2);
  EXPECT_EQ(hvio({"compare", "--collect", dir + "/cmp", "--no-plots"}), 2);
  EXPECT_EQ(hvio({"compare", "--collect", dir + "/cmp", "--jobs", "0"}), 2);
  EXPECT_EQ(hvio({"compare", "--out", dir + "/cmp", "--resume"}), 2);
  EXPECT_EQ(hvio({"compare", "--out", dir + "/cmp2"}), 2);  // no dataset, no config
}

}  // namespace
}  // namespace hvio::eval
