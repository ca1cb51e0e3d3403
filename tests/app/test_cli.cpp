#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "cli_runner.h"

namespace hvio {
namespace {

TEST(Cli, HelpListsEverySubcommand) {
  const test::CliResult r = test::runHvio("--help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* cmd : {"simulate", "run", "eval", "compare", "demo"}) {
    EXPECT_NE(r.out.find(cmd), std::string::npos) << cmd;
  }
}

// scripts/compare.sh rejects bad arguments before it builds, simulates or writes anything.
TEST(CompareScript, BadArgumentsExitWithTwo) {
  const test::TempDir tmp;
  const std::string out = tmp / "out";
  // Each case ends in `out`, so that a wrongly accepted one cannot write into the checkout.
  const std::vector<std::string> bad = {"--bogus",           "--seeds",           "--seeds x",
                                        "--seeds 0",         "--short --seeds 2", "--short --short",
                                        "--seeds 2 --short", "--albedo-cache x"};
  for (const std::string& args : bad) {
    const test::CliResult r = test::runCommand("bash scripts/compare.sh " + args + " " + out);
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_EQ(r.err.rfind("compare.sh: ", 0), 0u) << args << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << args;
  }
}

TEST(Cli, BadUsageExitsWithTwo) {
  EXPECT_EQ(test::runHvio("").exit_code, 2);
  EXPECT_EQ(test::runHvio("frobnicate").exit_code, 2);
  const test::CliResult r = test::runHvio("--no-such-flag");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty()) << "errors go to stderr";
}

}  // namespace
}  // namespace hvio
