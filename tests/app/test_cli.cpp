#include <gtest/gtest.h>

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

TEST(Cli, BadUsageExitsWithTwo) {
  EXPECT_EQ(test::runHvio("").exit_code, 2);
  EXPECT_EQ(test::runHvio("frobnicate").exit_code, 2);
  const test::CliResult r = test::runHvio("--no-such-flag");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty()) << "errors go to stderr";
}

}  // namespace
}  // namespace hvio
