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
  for (const char* cmd : {"simulate", "run", "eval", "compare", "import", "demo"}) {
    EXPECT_NE(r.out.find(cmd), std::string::npos) << cmd;
  }
}

// scripts/NAME rejects each of the bad argument lists with exit 2 and a message starting with
// "NAME: ", before it builds, simulates or writes anything. Each case ends in an output folder,
// so that a wrongly accepted one cannot write into the checkout.
void expectScriptRejects(const std::string& name, const std::vector<std::string>& bad) {
  const test::TempDir tmp;
  const std::string out = tmp / "out";
  for (const std::string& args : bad) {
    const test::CliResult r = test::runCommand("bash scripts/" + name + " " + args + " " + out);
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_EQ(r.err.rfind(name + ": ", 0), 0u) << args << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << args;
  }
}

TEST(CompareScript, BadArgumentsExitWithTwo) {
  expectScriptRejects("compare.sh", {"--bogus", "--seeds", "--seeds x", "--seeds 0",
                                     "--short --seeds 2", "--short --short", "--seeds 2 --short",
                                     "--albedo-cache x", "--update-results --check-results"});
}

// Checked before anything is installed or built.
TEST(FuzzScript, BadArgumentsExitWithTwo) {
  for (const char* seconds : {"x", "0", "-5", "1.5"}) {
    const test::CliResult r =
        test::runCommand("bash scripts/fuzz.sh " + std::string(seconds) + " fuzz_tum");
    EXPECT_EQ(r.exit_code, 2) << seconds;
    EXPECT_NE(r.err.find("fuzz.sh: SECONDS must be a positive whole number"), std::string::npos)
        << r.err;
  }
  const test::CliResult target = test::runCommand("bash scripts/fuzz.sh 30 fuzz_tum fuzz_bogus");
  EXPECT_EQ(target.exit_code, 2);
  EXPECT_NE(target.err.find("fuzz.sh: unknown target 'fuzz_bogus'"), std::string::npos)
      << target.err;
}

TEST(InitSweepScript, BadArgumentsExitWithTwo) {
  expectScriptRejects("init_sweep.sh", {"--bogus", "--seeds", "--seeds x", "--seeds '5 x'",
                                        "--update-results --check-results",
                                        "--check-results --update-results", "a"});
}

// scripts/init_table.py groups a start-height sweep's runs by config, height and take-off type:
// medians over the initialized runs, the targets met over all of them, the IMU scales taken.
TEST(InitTable, MediansAndTargetsPerConfigHeightAndTakeoff) {
  const test::TempDir tmp;
  const auto metrics = [](double x, double pitch, double v) {
    return "{\"initialized\": true, \"init_window\": {\"rmse_translation_m\": {\"x\": " +
           std::to_string(x) +
           ", \"y\": 0.01, \"z\": 0.01}, \"rmse_euler_deg\": {\"roll\": 0.2, \"pitch\": " +
           std::to_string(pitch) + "}, \"rmse_velocity_mps\": {\"norm\": " + std::to_string(v) +
           "}}}";
  };
  std::string runs;
  const auto addRun = [&](const std::string& dataset, const std::string& config, double height,
                          const std::string& metrics_json) {
    const std::string dir = tmp / ("runs/" + dataset + "__" + config);
    std::filesystem::create_directories(dir + "/eval");
    if (!metrics_json.empty()) test::writeText(dir + "/eval/metrics.json", metrics_json);
    test::writeText(dir + "/run.json",
                    "{\"init\": {\"scale_source\": \"" +
                        std::string(dataset.find("lawn") != std::string::npos ? "imu" : "plane") +
                        "\"}}");
    const std::string h = std::to_string(height);
    runs += std::string(runs.empty() ? "" : ", ") + "{\"dataset\": \"" + dataset +
            "\", \"config\": \"" + config + "@estimator.init.start_height_m=" + h +
            "\", \"overrides\": [\"estimator.init.start_height_m=" + h + "\"], \"run_dir\": \"" +
            dir + "\"}";
  };
  addRun("vertical_helipad_s5", "paper", 0.5, metrics(0.02, 0.3, 0.05));
  addRun("vertical_lawn_s5", "paper", 0.5, metrics(0.04, 0.7, 0.05));
  addRun("vertical_asphalt_s5", "paper", 0.5, "");  // never initialized: no metrics
  addRun("oblique_helipad_s5", "paper", 0.5, metrics(0.01, 0.2, 0.02));
  test::writeText(tmp / "plan.json", "{\"runs\": [" + runs + "]}");
  const test::CliResult r =
      test::runCommand("/usr/bin/python3 scripts/init_table.py " + std::string(tmp.path()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("| paper | 0.5 | vertical | 2/3 | 0.030 | 0.010 | 0.010 | 0.200 | 0.500 "
                       "| 0.050 | 1/3 | 1/2 |"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("| paper | 0.5 | oblique | 1/1 | 0.010 |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| 1/1 | 0/1 |"), std::string::npos) << r.out;
  // A damaged run.json of an initialized run: exit 2 naming the run.
  test::writeText(tmp / "runs/oblique_helipad_s5__paper/run.json", "{\"init\": ");
  const test::CliResult damaged =
      test::runCommand("/usr/bin/python3 scripts/init_table.py " + std::string(tmp.path()));
  EXPECT_EQ(damaged.exit_code, 2);
  EXPECT_NE(damaged.err.find("oblique_helipad_s5__paper"), std::string::npos) << damaged.err;
  // Bad input: no plan, a run without the swept key.
  EXPECT_EQ(test::runCommand("/usr/bin/python3 scripts/init_table.py " + tmp / "none").exit_code,
            2);
  test::writeText(tmp / "plan.json",
                  "{\"runs\": [{\"dataset\": \"a\", \"config\": \"b\", "
                  "\"run_dir\": \"c\"}]}");
  const test::CliResult no_key =
      test::runCommand("/usr/bin/python3 scripts/init_table.py " + std::string(tmp.path()));
  EXPECT_EQ(no_key.exit_code, 2);
  EXPECT_NE(no_key.err.find("has no estimator.init.start_height_m"), std::string::npos)
      << no_key.err;
  test::writeText(tmp / "plan.json",
                  "{\"runs\": [{\"overrides\": [\"estimator.init.start_height_m=x\"]}]}");
  EXPECT_EQ(test::runCommand("/usr/bin/python3 scripts/init_table.py " + std::string(tmp.path()))
                .exit_code,
            2);
}

// scripts/reference_change.py pairs two compares' runs by dataset and config and gives, per config
// and group (take-offs, long flight), the medians under each reference and of the ATE change.
TEST(ReferenceChange, MediansPerConfigAndGroupOverThePairedRuns) {
  const test::TempDir tmp;
  const std::string header =
      "dataset,config,status,ate_rmse_m,init_rmse_x_m,init_rmse_y_m,init_rmse_z_m\n";
  test::writeText(tmp / "a.csv", header +
                                     "vt_s1,base,ok,0.10,0.03,0.0,0.04\n"
                                     "vt_s2,base,ok,0.20,0.03,0.0,0.04\n"
                                     "long_flight,base,ok,1.00,0.03,0.0,0.04\n"
                                     "vt_s3,base,failed,,,,\n");
  test::writeText(tmp / "b.csv", header +
                                     "vt_s1,base,ok,0.12,0.06,0.0,0.08\n"
                                     "vt_s2,base,ok,0.18,0.06,0.0,0.08\n"
                                     "long_flight,base,ok,0.90,0.03,0.0,0.04\n"
                                     "vt_s3,base,ok,0.30,0.03,0.0,0.04\n");
  const std::string script = "/usr/bin/python3 scripts/reference_change.py ";
  const test::CliResult r = test::runCommand(script + tmp / "a.csv" + " " + tmp / "b.csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Changes +20 % and -10 %: median +5 %; init RMSE norms 0.05 and 0.10.
  EXPECT_NE(r.out.find("| take-offs | base | 2 | 0.150 | 0.150 | +5.0 % | 0.050 | 0.100 |"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("| long flight | base | 1 | 1.000 | 0.900 | -10.0 % |"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("Left out: 1 failed runs in A, 0 in B, 1 unpaired."), std::string::npos)
      << r.out;
  // Bad input: a missing file, a file that is no compare.csv, bad usage.
  const test::CliResult missing = test::runCommand(script + tmp / "none.csv " + tmp / "b.csv");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("none.csv"), std::string::npos) << missing.err;
  test::writeText(tmp / "c.csv", "dataset,config\nx,y\n");
  const test::CliResult other = test::runCommand(script + tmp / "c.csv " + tmp / "b.csv");
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_NE(other.err.find("no column status"), std::string::npos) << other.err;
  EXPECT_EQ(test::runCommand(script + tmp / "a.csv").exit_code, 2);
}

// scripts/results_section.py writes a compare.md into its section of a results file and checks
// that section against a compare.md: a changed number fails, a changed real-time factor does not.
TEST(ResultsSection, UpdateWritesTheTableAndCheckFailsOnAnyNumberButTheTiming) {
  const test::TempDir tmp;
  const std::string script = "/usr/bin/python3 scripts/results_section.py ";
  const std::string key = "'compare.sh --short' ";
  const auto compareMd = [](const std::string& ate, const std::string& rtf) {
    return "# Comparison\n\n| dataset | config | ATE [m] | real-time factor |\n|---|---|---|---|\n"
           "| a | baseline | " +
           ate + " | " + rtf + " |\n\n## Change vs baseline\n";
  };
  test::writeText(tmp / "results.md",
                  "# Results\n\nprose\n\n<!-- begin: compare.sh --short -->\nold\n"
                  "<!-- end: compare.sh --short -->\n\nmore prose\n");
  test::writeText(tmp / "made.md", compareMd("0.065", "2.77"));
  const std::string files = tmp / "made.md" + " " + tmp / "results.md";
  ASSERT_EQ(test::runCommand(script + "update " + key + files).exit_code, 0);
  const std::string results = test::readText(tmp / "results.md");
  EXPECT_NE(results.find("| a | baseline | 0.065 | 2.77 |"), std::string::npos) << results;
  EXPECT_NE(results.find("\n### Change vs baseline\n"), std::string::npos) << results;
  EXPECT_EQ(results.find("old"), std::string::npos) << results;
  EXPECT_NE(results.find("more prose"), std::string::npos) << results;
  EXPECT_EQ(test::runCommand(script + "check " + key + files).exit_code, 0);
  test::writeText(tmp / "made.md", compareMd("0.065", "3.10"));
  EXPECT_EQ(test::runCommand(script + "check " + key + files).exit_code, 0);
  test::writeText(tmp / "made.md", compareMd("0.066", "2.77"));
  const test::CliResult changed = test::runCommand(script + "check " + key + files);
  EXPECT_EQ(changed.exit_code, 1);
  EXPECT_NE(changed.err.find("differs"), std::string::npos) << changed.err;
  // Bad input: no such section, not a compare.md, bad usage.
  EXPECT_EQ(test::runCommand(script + "check 'compare.sh' " + files).exit_code, 2);
  test::writeText(tmp / "other.md", "hello\n");
  EXPECT_EQ(test::runCommand(script + "check " + key + tmp / "other.md" + " " + tmp / "results.md")
                .exit_code,
            2);
  EXPECT_EQ(test::runCommand(script + "write " + key + files).exit_code, 2);
}

// scripts/test.sh takes --quick or nothing, and rejects anything else before it builds.
TEST(TestScript, UnknownArgumentExitsWithTwo) {
  const test::CliResult r = test::runCommand("bash scripts/test.sh --bogus");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.rfind("test.sh: unknown argument '--bogus'", 0), 0u) << r.err;
}

// scripts/check_layering.sh (run by CI) passes this tree and names each include against the
// layering of DESIGN §1 in a tree that has them.
TEST(LayeringScript, NamesEveryIncludeAgainstTheLayering) {
  EXPECT_EQ(test::runCommand("bash scripts/check_layering.sh").exit_code, 0);
  const test::TempDir tmp;
  std::filesystem::create_directories(tmp / "lib/io");
  std::filesystem::create_directories(tmp / "lib/sim");
  std::filesystem::create_directories(tmp / "eval");
  test::writeText(tmp / "lib/io/reader.cpp",
                  "#include \"core/error.h\"\n#include \"backend/x.h\"\n");
  test::writeText(tmp / "lib/sim/scene.h", "#include \"io/config.h\"\n");
  test::writeText(tmp / "eval/plots.h", "#include <vector>\n#include \"sim/scene.h\"\n");
  const test::CliResult r = test::runCommand("bash scripts/check_layering.sh " + tmp.path());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("lib/io/reader.cpp:2: io includes backend/"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("eval/plots.h:2: eval includes sim/"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("lib/sim/"), std::string::npos) << "sim may include io: " << r.err;
  EXPECT_NE(r.err.find("2 include(s) against the layering"), std::string::npos) << r.err;
}

// issue 20: a reference with two rows at one time (TUM RGB-D writes 0.1 ms) evaluates with one
// warning and the first of the rows; a time that decreases is exit 2 naming the file and line.
TEST(Cli, EvalKeepsTheFirstOfRepeatedReferenceTimes) {
  const test::TempDir tmp;
  test::writeText(tmp / "gt.tum",
                  "1.0 0 0 0 0 0 0 1\n1.1 1 0 0 0 0 0 1\n1.1 5 0 0 0 0 0 1\n1.2 2 0 0 0 0 0 1\n"
                  "1.3 3 0 0 0 0 0 1\n");
  test::writeText(tmp / "est.tum",
                  "1.0 0 0 0 0 0 0 1\n1.1 1 0 0 0 0 0 1\n1.2 2 0 0 0 0 0 1\n1.3 3 0 0 0 0 0 1\n");
  const std::string files = "eval --reference " + (tmp / "gt.tum") + " --estimate " +
                            (tmp / "est.tum") + " --align none --no-plots --out ";
  const test::CliResult r = test::runHvio(files + (tmp / "out"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("gt.tum: 1 repeated timestamp, the first row of each kept"),
            std::string::npos)
      << r.err;
  // The row at 1.1 s is compared with the reference's first row there (x = 1), not the second.
  EXPECT_NE(
      test::readText(tmp / "out/errors.csv").find("\n0.100000000,1100000000,0,1,0,0,1,0,0,0,"),
      std::string::npos);

  test::writeText(tmp / "gt.tum", "1.0 0 0 0 0 0 0 1\n1.1 1 0 0 0 0 0 1\n1.05 5 0 0 0 0 0 1\n");
  const test::CliResult back = test::runHvio(files + (tmp / "out_back"));
  EXPECT_EQ(back.exit_code, 2);
  EXPECT_NE(back.err.find("gt.tum:3: field 'column 1 (timestamp)'"), std::string::npos) << back.err;
  EXPECT_FALSE(std::filesystem::exists(tmp / "out_back"));
}

TEST(Demo, RejectsBadArguments) {
  EXPECT_EQ(test::runHvio("demo --duration -3").exit_code, 2);
  EXPECT_EQ(test::runHvio("demo --bogus").exit_code, 2);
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
