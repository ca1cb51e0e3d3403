#include <filesystem>

#include <gtest/gtest.h>

#include "cli_runner.h"

namespace hvio::test {
namespace {

const std::string kSmall =
    " --set camera.width=80 --set camera.height=50 --set scene_texture.size=256";

TEST(SimulateCli, WritesTheDatasetAndPrintsItsPath) {
  TempDir dir;
  const CliResult r = runHvio("simulate --scenario configs/sim/vertical_takeoff.yaml --out " +
                              (dir / "ds") + " --seed 4 --duration 0.5" + kSmall);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, (dir / "ds") + "\n");
  EXPECT_TRUE(std::filesystem::exists(dir / "ds/mav0/cam0/data/1600000000500000000.png"));
  EXPECT_FALSE(std::filesystem::exists(dir / "ds/mav0/cam0/data/1600000000550000000.png"));
  // Not a terminal: no progress output.
  EXPECT_EQ(r.err.find("frames/s"), std::string::npos);
}

TEST(SimulateCli, BadInputExitsWithTwoNamingTheProblem) {
  TempDir dir;
  const std::string base =
      "simulate --scenario configs/sim/vertical_takeoff.yaml --out " + (dir / "ds");
  const CliResult scene = runHvio(base + " --set scene=moon");
  EXPECT_EQ(scene.exit_code, 2);
  EXPECT_NE(scene.err.find("scene"), std::string::npos) << scene.err;
  EXPECT_EQ(runHvio(base + " --duration -1").exit_code, 2);
  EXPECT_EQ(runHvio(base + " --set camera.nonsense=1").exit_code, 2);
  EXPECT_EQ(runHvio("simulate --scenario configs/sim/missing.yaml --out " + (dir / "ds")).exit_code,
            2);
  EXPECT_EQ(runHvio("simulate --scenario configs/sim/vertical_takeoff.yaml").exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir / "ds"));
}

}  // namespace
}  // namespace hvio::test
