#include "eval/compare.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <sys/wait.h>

#include <spdlog/spdlog.h>

#include "core/error.h"
#include "eval/compare_plan.h"
#include "eval/fixture.h"
#include "test_utils.h"

namespace hvio::eval {
namespace {
namespace fs = std::filesystem;

std::string readAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::vector<std::string>> readCsv(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> fields;
    std::stringstream ss(line);
    for (std::string f; std::getline(ss, f, ',');) fields.push_back(f);
    if (!line.empty() && line.back() == ',') fields.push_back("");
    rows.push_back(fields);
  }
  return rows;
}

Metrics metrics(double x, double y, double z, double ate) {
  Metrics m;
  WindowMetrics w;
  w.translation_m = AxisRmse{x, y, z, std::sqrt(x * x + y * y + z * z)};
  m.init_window = w;
  m.long_term.ate_m.norm = ate;
  m.long_term.max_abs_error_m = Vec3(0.5, 2.0, 1.0);
  m.long_term.drift_percent = 1.0;
  m.initialized = true;
  m.init_time_s = 20.0;
  m.real_time_factor = 2.0;
  return m;
}

TEST(Compare, RelativeChange) {
  EXPECT_NEAR(*relativeChangePercent(0.1, 0.0616), -38.4, 1e-9);
  EXPECT_NEAR(*relativeChangePercent(2.0, 3.0), 50.0, 1e-12);
  EXPECT_FALSE(relativeChangePercent(0.0, 1.0));
  EXPECT_FALSE(relativeChangePercent(std::nullopt, 1.0));
  EXPECT_FALSE(relativeChangePercent(1.0, std::nullopt));
}

TEST(Compare, TableAndChangeAgainstTheFirstConfigOnHandMadeMetrics) {
  const hvio::test::TempDir tmp;
  const std::string dir = tmp.path();
  // The paper's IV.A numbers: RMSE reduced by 38.4 %, 89.9 % and 79.3 % in x, y and z.
  std::vector<CompareRow> rows(4);
  rows[0] = {"takeoff", "baseline", "r0", "e0", metrics(0.1, 0.2, 0.3, 1.0), ""};
  rows[1] = {"takeoff", "paper", "r1", "e1", metrics(0.0616, 0.0202, 0.0621, 0.5), ""};
  rows[2] = {"lawn", "baseline", "r2", "e2", std::nullopt, "hvio run exited with 1"};
  rows[3] = {"lawn", "paper", "r3", "e3", metrics(1, 1, 1, 1), ""};
  writeComparison(rows, dir);

  const std::string md = readAll(dir + "/compare.md");
  EXPECT_NE(md.find("## Change vs baseline"), std::string::npos) << md;
  EXPECT_NE(
      md.find("| takeoff | paper | -38.4 % | -89.9 % | -79.3 % | -50.0 % | +0.0 % | +0.0 % |"),
      std::string::npos)
      << md;
  EXPECT_NE(
      md.find("paper on takeoff: init-window RMSE -38.4 %, -89.9 % and -79.3 % in x, y and z"),
      std::string::npos)
      << md;
  // The lawn baseline failed: its row says so and lawn/paper has no change to report.
  EXPECT_NE(md.find("| lawn | baseline | failed |"), std::string::npos) << md;
  EXPECT_NE(md.find("| lawn | paper | n/a | n/a | n/a | n/a | n/a | n/a |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("- lawn / baseline: hvio run exited with 1"), std::string::npos) << md;
  // Over both datasets: the baseline ran once of twice; paper is better on the one dataset both
  // have (takeoff, -50 %); the medians are sample medians (of 0.5 and 1: 0.75; of 0.0625 and 1:
  // 0.531).
  EXPECT_NE(
      md.find("| baseline | 1/2 | 1/2 | 0.100 | 0.200 | 0.300 | 1.000 | 1.000 | 2.000 |  |  |"),
      std::string::npos)
      << md;
  EXPECT_NE(md.find("| paper | 2/2 | 2/2 | 0.531 | 0.510 | 0.531 | 0.750 | 1.000 | 2.000 | -50.0 % "
                    "| [-50.0, -50.0] % | 1/1 | 1.000 |"),
            std::string::npos)
      << md;

  const auto csv = readCsv(dir + "/compare.csv");
  ASSERT_EQ(csv.size(), 5u);
  const std::vector<std::string>& header = csv[0];
  const auto col = [&](const std::string& name) {
    return static_cast<size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  ASSERT_LT(col("change_init_rmse_x_m_percent"), header.size());
  EXPECT_EQ(csv[2][col("config")], "paper");
  EXPECT_EQ(csv[2][col("init_rmse_y_m")], "0.020200");
  EXPECT_EQ(csv[2][col("change_init_rmse_x_m_percent")], "-38.400");
  EXPECT_EQ(csv[2][col("change_init_rmse_y_m_percent")], "-89.900");
  EXPECT_EQ(csv[2][col("change_init_rmse_z_m_percent")], "-79.300");
  EXPECT_EQ(csv[2][col("max_abs_error_m")], "2.000000");            // the largest axis
  EXPECT_EQ(csv[1][col("change_init_rmse_x_m_percent")], "0.000");  // the baseline itself
  EXPECT_EQ(csv[3][col("status")], "failed");
  EXPECT_EQ(csv[3][col("ate_rmse_m")], "");
  EXPECT_EQ(csv[4][col("change_ate_rmse_m_percent")], "");
}

// compare.tex: the paper's Table 2 layout, a column group per config, the smallest value of each
// column in bold, the change against the first config below each dataset, LaTeX specials escaped.
TEST(Compare, TexTableInThePapersLayout) {
  const hvio::test::TempDir tmp;
  const std::string dir = tmp.path();
  std::vector<CompareRow> rows(4);
  rows[0] = {"take_off", "baseline", "r0", "e0", metrics(0.1, 0.2, 0.3, 1.0), ""};
  rows[1] = {"take_off", "paper", "r1", "e1", metrics(0.0616, 0.0202, 0.3, 0.5), ""};
  rows[2] = {"lawn", "baseline", "r2", "e2", metrics(0.2, 0.2, 0.2, 2.0), ""};
  rows[3] = {"lawn", "paper", "r3", "e3", std::nullopt, "hvio run exited with 1"};
  writeComparison(rows, dir, {"Errors \\& drift", "tab:x"});
  const std::string tex = readAll(dir + "/compare.tex");
  EXPECT_NE(tex.find("\\caption{Errors \\& drift}\n\\label{tab:x}"), std::string::npos) << tex;
  EXPECT_NE(tex.find("& \\multicolumn{5}{c}{baseline} & \\multicolumn{5}{c}{paper} \\\\"),
            std::string::npos)
      << tex;
  EXPECT_NE(tex.find("\\cmidrule(lr){2-6}\\cmidrule(lr){7-11}"), std::string::npos) << tex;
  // Paper is better in x, y and ATE; z ties (both bold); drift ties at 1.00.
  EXPECT_NE(tex.find("take\\_off & 0.100 & 0.200 & \\textbf{0.300} & 1.000 & \\textbf{1.00} & "
                     "\\textbf{0.062} & \\textbf{0.020} & \\textbf{0.300} & \\textbf{0.500} & "
                     "\\textbf{1.00} \\\\"),
            std::string::npos)
      << tex;
  EXPECT_NE(tex.find("\\quad\\textit{change [\\%]} &  &  &  &  &  & $-38.4$ & $-89.9$ & $+0.0$ & "
                     "$-50.0$ & $+0.0$ \\\\"),
            std::string::npos)
      << tex;
  // The failed run has no values; the summary is over the one dataset both have.
  EXPECT_NE(tex.find("lawn & \\textbf{0.200} & \\textbf{0.200} & \\textbf{0.200} & "
                     "\\textbf{2.000} & \\textbf{1.00} & -- & -- & -- & -- & -- \\\\"),
            std::string::npos)
      << tex;
  EXPECT_NE(
      tex.find("ATE lower, Wilcoxon $p$ & \\multicolumn{5}{c}{} & \\multicolumn{5}{c}{1 of 1, "
               "$p = 1.000$} \\\\"),
      std::string::npos)
      << tex;
  EXPECT_NE(tex.find("\\bottomrule\n\\end{tabular}}\n\\end{table*}\n"), std::string::npos) << tex;
}

// Six datasets, all with a lower ATE for paper: the exact two-sided Wilcoxon p is 2 / 2^6; the
// sample median of the changes (-50, -40, -30, -20, -10, -5 %) is -25 %, its bootstrap interval
// lies within their range.
TEST(Compare, SummaryGivesTheIntervalAndTheWilcoxonP) {
  const hvio::test::TempDir tmp;
  const std::string dir = tmp.path();
  std::vector<CompareRow> rows;
  const std::vector<double> paper_ate = {0.5, 0.6, 0.7, 0.8, 0.9, 0.95};
  for (size_t d = 0; d < paper_ate.size(); ++d) {
    const std::string dataset = "seed" + std::to_string(d);
    rows.push_back({dataset, "baseline", "", "", metrics(0.1, 0.1, 0.1, 1.0), ""});
    rows.push_back({dataset, "paper", "", "", metrics(0.1, 0.1, 0.1, paper_ate[d]), ""});
  }
  writeComparison(rows, dir);
  const std::string md = readAll(dir + "/compare.md");
  EXPECT_NE(md.find("| ATE change vs baseline | ATE change 95 % CI | ATE lower than baseline | "
                    "Wilcoxon p |"),
            std::string::npos)
      << md;
  const auto at = md.find("| paper | 6/6 |");
  ASSERT_NE(at, std::string::npos) << md;
  const std::string line = md.substr(at, md.find('\n', at) - at);
  EXPECT_NE(line.find("| -25.0 % | ["), std::string::npos) << line;
  EXPECT_NE(line.find("] % | 6/6 | 0.031 |"), std::string::npos) << line;
}

// A stand-in for `hvio run`: copies a prepared run into --out, fails for configs named *bad*,
// and records its arguments; with KILL_PARENT set it kills the shell that started it, as a job
// killed with its shell. As `hvio eval` it copies a prepared evaluation into RUN/eval (and fails
// without one).
std::string fakeRun(const std::string& dir, const std::string& prepared_run,
                    const std::string& prepared_eval = "") {
  std::string path = dir + "/fake_hvio";
  std::ofstream(path) << "#!/bin/sh\n"
                         "echo \"$@\" >> '"
                      << dir
                      << "/calls.txt'\n"
                         "out=''; cfg=''; run=''; command=''\n"
                         "while [ $# -gt 0 ]; do\n"
                         "  case \"$1\" in --out) out=\"$2\"; shift;; --config) cfg=\"$2\"; "
                         "shift;; --run) run=\"$2\"; shift;; run|eval) command=\"$1\";; esac\n"
                         "  shift\n"
                         "done\n"
                         "if [ \"$command\" = eval ]; then\n"
                         "  [ -n '"
                      << prepared_eval
                      << "' ] || exit 5\n"
                         "  mkdir -p \"$run/eval\" && exec cp '"
                      << prepared_eval
                      << "'/metrics.json \"$run/eval/\"\n"
                         "fi\n"
                         "[ -n \"$KILL_PARENT\" ] && kill -KILL $PPID && exit 9\n"
                         "case \"$cfg\" in *bad*) exit 3;; esac\n"
                         "mkdir -p \"$out\" && cp '"
                      << prepared_run << "'/* \"$out\"/\n";
  fs::permissions(path, fs::perms::owner_all);
  return path;
}

CompareOptions options(const std::string& dir) {
  CompareOptions o;
  o.datasets = {dir + "/fx/dataset"};
  o.configs = {dir + "/good.yaml", dir + "/bad.yaml"};
  o.out_dir = dir + "/out";
  o.overrides = {"estimator.pixel_deviation.mode=fixed"};
  o.eval.plots = false;
  std::ofstream(dir + "/good.yaml") << "base: x.yaml\n";
  std::ofstream(dir + "/bad.yaml") << "base: x.yaml\n";
  return o;
}

TEST(Compare, AFailedRunIsAFailedRowAndTheOthersAreStillWritten) {
  const hvio::test::TempDir tmp;
  const std::string dir = tmp.path();
  test::writeFixture(dir + "/fx");
  CompareOptions o = options(dir);
  o.executable = fakeRun(dir, dir + "/fx/run");
  const CompareResult r = runComparison(o);
  ASSERT_EQ(r.rows.size(), 2u);
  EXPECT_EQ(r.failed, 1u);
  ASSERT_TRUE(r.rows[0].metrics);
  EXPECT_FALSE(r.rows[1].metrics);
  EXPECT_EQ(r.rows[1].failure, "hvio run exited with 3");
  EXPECT_EQ(r.rows[0].run_dir, dir + "/out/runs/dataset__good");
  EXPECT_TRUE(fs::exists(dir + "/out/runs/dataset__good/eval/metrics.json"));
  // The evaluation in compare is the same as `hvio eval` on that run.
  EvalOptions e;
  e.dataset_dir = dir + "/fx/dataset";
  e.run_dir = dir + "/fx/run";
  e.plots = false;
  EXPECT_DOUBLE_EQ(r.rows[0].metrics->long_term.ate_m.norm,
                   evaluateRun(e).metrics.long_term.ate_m.norm);
  const std::string calls = readAll(dir + "/calls.txt");
  EXPECT_NE(
      calls.find("run --dataset " + dir + "/fx/dataset --config " + dir + "/good.yaml --out " +
                 dir + "/out/runs/dataset__good --set estimator.pixel_deviation.mode=fixed"),
      std::string::npos)
      << calls;
  const std::string md = readAll(r.compare_md);
  EXPECT_NE(md.find("| dataset | bad | failed |"), std::string::npos) << md;
  EXPECT_NE(md.find("| dataset | good | ok | yes |"), std::string::npos) << md;
}

// `hvio -q compare` (or -v) passes its log level to the runs it starts.
TEST(Compare, RunsLogAsMuchAsTheComparison) {
  const hvio::test::TempDir tmp;
  const std::string dir = tmp.path();
  test::writeFixture(dir + "/fx");
  CompareOptions o = options(dir);
  o.configs = {dir + "/good.yaml"};
  o.executable = fakeRun(dir, dir + "/fx/run");
  struct RestoreLevel {
    spdlog::level::level_enum level = spdlog::get_level();
    ~RestoreLevel() { spdlog::set_level(level); }
  } restore;
  std::vector<std::string> calls;
  for (const spdlog::level::level_enum l :
       {spdlog::level::info, spdlog::level::warn, spdlog::level::debug}) {
    spdlog::set_level(l);
    runComparison(o);
    calls.push_back(readAll(dir + "/calls.txt"));
    fs::remove(dir + "/calls.txt");
  }
  EXPECT_EQ(calls[0].rfind("run --dataset ", 0), 0u) << calls[0];
  EXPECT_EQ(calls[1].rfind("-q run --dataset ", 0), 0u) << calls[1];
  EXPECT_EQ(calls[2].rfind("-v run --dataset ", 0), 0u) << calls[2];
}

TEST(Compare, PlotsPerDatasetAndPerConfig) {
  const hvio::test::TempDir tmp;
  const std::string dir = tmp.path();
  test::writeFixture(dir + "/fx");
  CompareOptions o = options(dir);
  o.eval.plots = true;
  o.eval.plot.script = HVIO_PLOT_SCRIPT;  // beside build/hvio; this test runs from build/tests/eval
  o.executable = fakeRun(dir, dir + "/fx/run");
  const CompareResult r = runComparison(o);
  std::vector<std::string> names;
  for (const std::string& p : r.plots.files) names.push_back(fs::path(p).filename().string());
  // The failed "bad" config has no plots; "good" has the fixture's indicator values.
  EXPECT_EQ(names, (std::vector<std::string>{"errors_position_dataset.png",
                                             "homography_indicator_good.png",
                                             "init_boxplots_dataset.png"}));
  EXPECT_TRUE(fs::exists(dir + "/out/runs/dataset__good/eval/trajectory_top.png"));
}

// report.html: the headline, the failed run with its error, compare.md's tables, the figures
// embedded (SVG copies, though only PNG was asked for, and none left behind), each config's
// settings and how the output was made.
TEST(Compare, ReportHoldsTablesFiguresFailuresAndProvenance) {
  const hvio::test::TempDir tmp;
  const std::string dir = tmp.path();
  test::writeFixture(dir + "/fx");
  CompareOptions o = options(dir);
  o.eval.plots = true;
  o.eval.plot.script = HVIO_PLOT_SCRIPT;
  o.executable = fakeRun(dir, dir + "/fx/run");
  o.command_line = {"hvio", "compare", "--caption", "a b"};
  const CompareResult r = runComparison(o);
  ASSERT_EQ(r.report_html, dir + "/out/report.html");
  const std::string html = readAll(r.report_html);
  EXPECT_NE(html.find("2 runs, <strong class=\"failed\">1 failed</strong>"), std::string::npos)
      << html;
  EXPECT_NE(html.find("<li><strong>dataset / bad</strong>: failed: hvio run exited with 3</li>"),
            std::string::npos);
  EXPECT_NE(html.find("<th>init RMSE x [m]</th>"), std::string::npos);
  size_t svgs = 0;
  for (size_t at = html.find("data:image/svg+xml,"); at != std::string::npos;
       at = html.find("data:image/svg+xml,", at + 1)) {
    ++svgs;
  }
  EXPECT_EQ(svgs, 3u);  // the box plots, the error overlay and good's indicator
  // Self-contained: no script, style or image is fetched.
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  EXPECT_EQ(html.find("href=\"http"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir + "/out/.report-figures"));
  EXPECT_FALSE(fs::exists(dir + "/out/init_boxplots_dataset.svg"));
  EXPECT_NE(html.find("<code>" + dir +
                      "/good.yaml</code> <code>--set "
                      "estimator.pixel_deviation.mode=fixed</code>"),
            std::string::npos);
  EXPECT_NE(html.find("No run of it wrote run.json"), std::string::npos);  // bad exits first
  EXPECT_NE(html.find("\nhvio compare --caption &#39;a b&#39;</pre>"), std::string::npos);
  EXPECT_NE(html.find("jobs.txt: the command of each of the 2 runs"), std::string::npos);

  o.eval.report = false;
  EXPECT_EQ(runComparison(o).report_html, "");
  EXPECT_NE(readAll(dir + "/out/jobs.txt").find(" --no-report"), std::string::npos);
}

TEST(Compare, EveryRunFailingStillWritesTheTablesAndTheReport) {
  const hvio::test::TempDir tmp;
  const std::string dir = tmp.path();
  test::writeFixture(dir + "/fx");
  CompareOptions o = options(dir);
  o.executable = "/bin/false";
  const CompareResult r = runComparison(o);
  EXPECT_EQ(r.failed, 2u);
  EXPECT_TRUE(fs::exists(r.compare_csv));
  EXPECT_EQ(readCsv(r.compare_csv).size(), 3u);
  const std::string html = readAll(r.report_html);
  EXPECT_NE(html.find("<strong class=\"failed\">every run failed</strong>"), std::string::npos)
      << html;
  EXPECT_NE(html.find("<li><strong>dataset / good</strong>: failed: hvio run exited with 1</li>"),
            std::string::npos)
      << html;
}

TEST(Compare, AStaleRunIsNotEvaluatedAfterAFailure) {
  const hvio::test::TempDir tmp;
  const std::string dir = tmp.path();
  test::writeFixture(dir + "/fx");
  CompareOptions o = options(dir);
  o.configs = {dir + "/good.yaml"};
  o.executable = fakeRun(dir, dir + "/fx/run");
  EXPECT_EQ(runComparison(o).failed, 0u);
  o.executable = "/bin/false";
  EXPECT_EQ(runComparison(o).failed, 1u);
}

TEST(Compare, ARunWhoseOutputCannotBeEvaluatedIsAFailedRow) {
  const hvio::test::TempDir tmp;
  const std::string dir = tmp.path();
  test::writeFixture(dir + "/fx");
  std::ofstream(dir + "/fx/run/trajectory.csv") << "# nothing\n";
  CompareOptions o = options(dir);
  o.configs = {dir + "/good.yaml"};
  o.executable = fakeRun(dir, dir + "/fx/run");
  const CompareResult r = runComparison(o);
  EXPECT_EQ(r.failed, 1u);
  EXPECT_NE(r.rows[0].failure.find("evaluation failed"), std::string::npos) << r.rows[0].failure;
}

TEST(Compare, SameNamedDatasetsAndConfigsGetDistinctRunFolders) {
  const hvio::test::TempDir tmp;
  const std::string dir = tmp.path();
  test::writeFixture(dir + "/a/takeoff");
  test::writeFixture(dir + "/b/takeoff");
  CompareOptions o = options(dir);
  o.datasets = {dir + "/a/takeoff/dataset", dir + "/b/takeoff/dataset/"};
  fs::create_directories(dir + "/other");
  std::ofstream(dir + "/other/good.yaml") << "base: x.yaml\n";
  o.configs = {dir + "/good.yaml", dir + "/other/good.yaml"};
  o.executable = fakeRun(dir, dir + "/a/takeoff/run");
  const CompareResult r = runComparison(o);
  ASSERT_EQ(r.rows.size(), 4u);
  EXPECT_EQ(r.failed, 0u);
  EXPECT_EQ(r.rows[0].run_dir, dir + "/out/runs/dataset__good");
  EXPECT_EQ(r.rows[1].run_dir, dir + "/out/runs/dataset__good_2");
  EXPECT_EQ(r.rows[2].run_dir, dir + "/out/runs/dataset_2__good");
  EXPECT_EQ(r.rows[3].run_dir, dir + "/out/runs/dataset_2__good_2");
}

// With several jobs the rows come in the same (dataset, config) order with the same numbers,
// whichever run finishes first; a failed run keeps its row.
TEST(Compare, SeveralJobsWriteTheSameTablesAsOne) {
  const hvio::test::TempDir tmp;
  const std::string dir = tmp.path();
  test::writeFixture(dir + "/a/takeoff");
  test::writeFixture(dir + "/b/lawn");
  fs::rename(dir + "/b/lawn/dataset", dir + "/b/lawn_dataset");
  CompareOptions o = options(dir);
  o.datasets = {dir + "/a/takeoff/dataset", dir + "/b/lawn_dataset"};
  o.executable = fakeRun(dir, dir + "/a/takeoff/run");
  std::vector<std::string> md, csv;
  for (const int jobs : {1, 3}) {
    o.jobs = jobs;
    const CompareResult r = runComparison(o);
    EXPECT_EQ(r.failed, 2u);
    ASSERT_EQ(r.rows.size(), 4u);
    EXPECT_EQ(r.rows[1].config, "bad");
    EXPECT_EQ(r.rows[2].dataset, "lawn_dataset");
    md.push_back(readAll(r.compare_md));
    csv.push_back(readAll(r.compare_csv));
  }
  EXPECT_EQ(md[0], md[1]);
  EXPECT_EQ(csv[0], csv[1]);
  EXPECT_NE(md[0].find("| lawn_dataset | bad | failed |"), std::string::npos) << md[0];
}

// Each run of a pair waits for the other to start: it succeeds only if both run at once.
TEST(Compare, JobsRunAtTheSameTime) {
  const hvio::test::TempDir tmp;
  const std::string dir = tmp.path();
  test::writeFixture(dir + "/fx");
  const std::string runner = dir + "/meet_hvio";
  std::ofstream(runner) << "#!/bin/sh\n"
                           "touch '"
                        << dir
                        << "/started_'$$\n"
                           "i=0\n"
                           "while [ $(ls '"
                        << dir
                        << "' | grep -c '^started_') -lt 2 ]; do\n"
                           "  i=$((i + 1)); [ $i -gt 200 ] && exit 4; sleep 0.05\n"
                           "done\n"
                           "exec '"
                        << fakeRun(dir, dir + "/fx/run") << "' \"$@\"\n";
  fs::permissions(runner, fs::perms::owner_all);
  CompareOptions o = options(dir);
  o.configs = {dir + "/good.yaml", dir + "/good2.yaml"};
  std::ofstream(dir + "/good2.yaml") << "base: x.yaml\n";
  o.executable = runner;
  o.jobs = 2;
  const CompareResult r = runComparison(o);
  EXPECT_EQ(r.failed, 0u) << (r.rows.empty() ? "" : r.rows[0].failure);
}

// Each swept value is a config of its own: named in the rows, its own run folder, passed as one
// more --set after the comparison's.
TEST(Compare, ASweepRunsEveryConfigPerValue) {
  const hvio::test::TempDir tmp;
  const std::string dir = tmp.path();
  test::writeFixture(dir + "/fx");
  CompareOptions o = options(dir);
  o.configs = {dir + "/good.yaml"};
  o.sweeps = {"estimator.init.start_height_m=0.5,2", "estimator.pixel_deviation.fixed_px=1"};
  o.executable = fakeRun(dir, dir + "/fx/run");
  std::vector<std::vector<std::string>> checked;
  o.check_config = [&](const std::string&, const std::vector<std::string>& overrides) {
    checked.push_back(overrides);
  };
  const CompareResult r = runComparison(o);
  ASSERT_EQ(r.rows.size(), 2u);
  EXPECT_EQ(r.failed, 0u);
  const std::string a =
      "good@estimator.init.start_height_m=0.5,estimator.pixel_deviation.fixed_px=1";
  EXPECT_EQ(r.rows[0].config, a);
  EXPECT_EQ(r.rows[1].config,
            "good@estimator.init.start_height_m=2,estimator.pixel_deviation.fixed_px=1");
  EXPECT_EQ(r.rows[0].run_dir, dir + "/out/runs/dataset__" + a);
  const std::string calls = readAll(dir + "/calls.txt");
  EXPECT_NE(calls.find("--set estimator.pixel_deviation.mode=fixed --set "
                       "estimator.init.start_height_m=0.5 --set "
                       "estimator.pixel_deviation.fixed_px=1 --error-file "),
            std::string::npos)
      << calls;
  // The config with --set, then once per swept value.
  ASSERT_EQ(checked.size(), 4u);
  EXPECT_EQ(checked[0], o.overrides);
  EXPECT_EQ(checked[2].back(), "estimator.init.start_height_m=2");
  const std::string md = readAll(r.compare_md);
  EXPECT_NE(md.find("| dataset | " + a + " | ok |"), std::string::npos) << md;
}

// A config or swept value the run would refuse stops the comparison before anything is run or
// written; a bad sweep value is named as --sweep with its key.
TEST(Compare, ABadSweepValueStopsBeforeAnyRun) {
  const hvio::test::TempDir tmp;
  const std::string dir = tmp.path();
  test::writeFixture(dir + "/fx");
  CompareOptions o = options(dir);
  o.sweeps = {"estimator.init.start_height_m=0.5,high"};
  o.executable = fakeRun(dir, dir + "/fx/run");
  o.check_config = [](const std::string& config, const std::vector<std::string>& overrides) {
    for (const std::string& s : overrides) {
      if (s.find("=high") != std::string::npos) throw InputError("--set " + s, 0, "x", "number");
      if (s.find("=broken") != std::string::npos) throw InputError(config, 3, "y", "unknown key");
    }
  };
  try {
    runComparison(o);
    ADD_FAILURE() << "bad sweep value accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "--sweep");
    EXPECT_EQ(e.field(), "estimator.init.start_height_m");
    EXPECT_NE(std::string(e.what()).find("value 'high' with " + dir + "/good.yaml"),
              std::string::npos)
        << e.what();
  }
  o.sweeps = {"estimator.init.start_height_m="};
  EXPECT_THROW(runComparison(o), InputError);
  // A bad --set is the config's error, not the sweep's.
  o.sweeps = {"estimator.init.start_height_m=1"};
  o.overrides = {"estimator.init.method=broken"};
  try {
    runComparison(o);
    ADD_FAILURE() << "bad config accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), dir + "/good.yaml");
  }
  EXPECT_FALSE(fs::exists(dir + "/calls.txt"));
  EXPECT_FALSE(fs::exists(dir + "/out"));
}

TEST(Compare, BadOptionsAreInputErrors) {
  const hvio::test::TempDir tmp;
  const std::string dir = tmp.path();
  test::writeFixture(dir + "/fx");
  CompareOptions o = options(dir);
  o.configs.push_back(dir + "/missing.yaml");
  EXPECT_THROW(runComparison(o), InputError);
  o = options(dir);
  o.datasets.push_back(dir + "/missing_dataset");
  EXPECT_THROW(runComparison(o), InputError);
  o = options(dir);
  o.configs.clear();
  EXPECT_THROW(runComparison(o), InputError);
  o = options(dir);
  o.datasets.clear();
  EXPECT_THROW(runComparison(o), InputError);
  o = options(dir);
  o.out_dir.clear();
  EXPECT_THROW(runComparison(o), InputError);
  o = options(dir);
  o.out_dir = dir + "/good.yaml/out";  // below a file
  EXPECT_THROW(runComparison(o), InputError);
  for (const int jobs : {0, -2}) {
    o = options(dir);
    o.jobs = jobs;
    try {
      runComparison(o);
      ADD_FAILURE() << "jobs " << jobs << " accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "--jobs");
    }
  }
}

// The fixture's run evaluated as `hvio eval` would, for the fake's eval to hand out.
std::string preparedEval(const std::string& dir) {
  EvalOptions e;
  e.dataset_dir = dir + "/fx/dataset";
  e.run_dir = dir + "/fx/run";
  e.out_dir = dir + "/prepared_eval";
  e.plots = false;
  evaluateRun(e);
  return e.out_dir;
}

// The exit status of a shell command.
int shellStatus(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

size_t lines(const std::string& path) { return readCsv(path).size(); }

TEST(CompareScaleOut, PlanOnlyWritesTheJobsAndRunsNothing) {
  const hvio::test::TempDir tmp;
  const std::string dir = tmp.path();
  test::writeFixture(dir + "/fx");
  CompareOptions o = options(dir);
  o.executable = fakeRun(dir, dir + "/fx/run");
  o.sweeps = {"estimator.init.start_height_m=0.5,2"};
  o.plan_only = true;
  const CompareResult r = runComparison(o);
  EXPECT_EQ(r.planned, 4u);
  EXPECT_TRUE(r.rows.empty());
  EXPECT_EQ(lines(r.jobs_txt), 4u);
  EXPECT_FALSE(fs::exists(dir + "/calls.txt"));
  EXPECT_TRUE(fs::is_empty(dir + "/out/runs"));
  const ComparePlan plan = readPlan(dir + "/out");
  ASSERT_EQ(plan.runs.size(), 4u);
  EXPECT_EQ(plan.executable, dir + "/fake_hvio");
  EXPECT_EQ(plan.runs[1].config, "good@estimator.init.start_height_m=2");
  EXPECT_EQ(plan.runs[1].config_file, dir + "/good.yaml");
  EXPECT_EQ(plan.runs[1].overrides,
            (std::vector<std::string>{"estimator.pixel_deviation.mode=fixed",
                                      "estimator.init.start_height_m=2"}));
  EXPECT_EQ(plan.runs[3].run_dir, dir + "/out/runs/dataset__bad@estimator.init.start_height_m=2");
  EXPECT_FALSE(plan.eval.plots);
  EXPECT_EQ(hvio::test::readText(r.jobs_txt).find("--no-plots") != std::string::npos, true);
}

// jobs.txt run line by line by /bin/sh, as a Slurm array or GNU parallel would, collects to the
// same tables as the comparison that runs them itself; a failing line says why and exits so.
TEST(CompareScaleOut, JobsRunByTheShellCollectAsTheComparisonDoes) {
  const hvio::test::TempDir tmp;
  const std::string dir = tmp.path();
  test::writeFixture(dir + "/fx");
  CompareOptions o = options(dir);
  o.configs = {dir + "/good.yaml", dir + "/it's good.yaml", dir + "/bad.yaml"};
  std::ofstream(dir + "/it's good.yaml") << "base: x.yaml\n";
  o.executable = fakeRun(dir, dir + "/fx/run", preparedEval(dir));
  const std::string itself = readAll(runComparison(o).compare_csv);

  o.plan_only = true;
  const CompareResult planned = runComparison(o);
  std::ifstream jobs(planned.jobs_txt);
  std::vector<int> status;
  for (std::string line; std::getline(jobs, line);) {
    std::ofstream(dir + "/job.sh") << line << '\n';
    status.push_back(shellStatus("/bin/sh '" + dir + "/job.sh'"));
  }
  EXPECT_EQ(status, (std::vector<int>{0, 0, 3}));
  EXPECT_EQ(readAll(dir + "/out/runs/dataset__bad.failed"), "hvio run exited with 3\n");
  CollectOptions c;
  c.out_dir = dir + "/out";
  const CompareResult collected = collectComparison(c);
  EXPECT_EQ(collected.failed, 1u);
  EXPECT_EQ(collected.rows[2].failure, "hvio run exited with 3");
  EXPECT_EQ(readAll(collected.compare_csv), itself);
  // The eval step of a line fails on its own record.
  fs::remove_all(dir + "/out/runs/dataset__good");
  o.executable = fakeRun(dir, dir + "/fx/run");  // no evaluation to hand out
  o.configs = {dir + "/good.yaml"};
  const CompareResult one = runComparison(o);
  EXPECT_EQ(shellStatus("/bin/sh '" + one.jobs_txt + "'"), 5);
  EXPECT_EQ(readAll(dir + "/out/runs/dataset__good.failed"), "hvio eval exited with 5\n");
}

TEST(CompareScaleOut, CollectSaysWhatIsMissingAndResumeRunsOnlyThat) {
  const hvio::test::TempDir tmp;
  const std::string dir = tmp.path();
  test::writeFixture(dir + "/fx");
  CompareOptions o = options(dir);
  o.configs.clear();
  for (const std::string name : {"a", "b", "c", "d"}) {
    o.configs.push_back(dir + "/" + name + ".yaml");
    std::ofstream(o.configs.back()) << "base: x.yaml\n";
  }
  o.executable = fakeRun(dir, dir + "/fx/run");
  const CompareResult first = runComparison(o);
  ASSERT_EQ(first.failed, 0u);
  const std::string csv = readAll(first.compare_csv);
  const std::string runs = dir + "/out/runs/dataset__";
  fs::remove_all(runs + "b");  // never ran
  // c's job killed with its shell (by Slurm's time limit, say) while `hvio run` wrote its output.
  std::ifstream jobs(first.jobs_txt);
  std::string line;
  for (int i = 0; i < 3; ++i) std::getline(jobs, line);
  std::ofstream(dir + "/job.sh") << line << '\n';
  EXPECT_NE(shellStatus("KILL_PARENT=1 /bin/sh '" + dir + "/job.sh'"), 0);
  fs::create_directories(runs + "c.partial-x1Yz9Q");
  fs::remove_all(runs + "d");  // the shell saw `hvio run` killed
  std::ofstream(runs + "d.failed") << "hvio run exited with 137\n";
  fs::remove(dir + "/calls.txt");

  CollectOptions c;
  c.out_dir = dir + "/out";
  const CompareResult collected = collectComparison(c);
  EXPECT_EQ(collected.failed, 3u);
  EXPECT_EQ(collected.rows[1].failure, "not run");
  EXPECT_EQ(collected.rows[2].failure, "started and did not finish (killed?)");
  EXPECT_EQ(collected.rows[3].failure, "hvio run exited with 137 (killed by signal 9, Killed)");
  const std::string md = readAll(collected.compare_md);
  EXPECT_NE(md.find("- dataset / b: not run"), std::string::npos) << md;
  EXPECT_FALSE(fs::exists(dir + "/calls.txt"));

  c.resume = true;
  c.jobs = 2;
  const CompareResult resumed = collectComparison(c);
  EXPECT_EQ(resumed.failed, 0u);
  EXPECT_EQ(lines(dir + "/calls.txt"), 3u);  // b, c and d; a was kept
  EXPECT_EQ(readAll(dir + "/calls.txt").find("/a.yaml"), std::string::npos);
  EXPECT_FALSE(fs::exists(runs + "c.partial-x1Yz9Q"));
  EXPECT_FALSE(fs::exists(runs + "d.failed"));
  EXPECT_EQ(readAll(resumed.compare_csv), csv);
}

TEST(CompareScaleOut, CollectingWhatIsNotAComparisonIsAnInputError) {
  const hvio::test::TempDir tmp;
  const std::string dir = tmp.path();
  CollectOptions c;
  c.out_dir = dir + "/missing";
  EXPECT_THROW(collectComparison(c), InputError);
  c.out_dir = dir;
  try {
    collectComparison(c);
    ADD_FAILURE() << "a folder without plan.json collected";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--collect");
  }
  const auto refused = [&](const std::string& plan, const std::string& field) {
    std::ofstream(dir + "/plan.json") << plan;
    try {
      collectComparison(c);
      ADD_FAILURE() << plan;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), field) << plan;
      EXPECT_EQ(e.file(), dir + "/plan.json");
    }
  };
  refused("{\"runs\": []}\n", "hvio_compare_plan");
  refused("{\"hvio_compare_plan\": 2}\n", "hvio_compare_plan");
  const std::string head =
      "{\"hvio_compare_plan\": 1, \"out_dir\": \"o\", \"executable\": \"h\", "
      "\"log_flag\": \"\",\n\"eval\": {\"frame\": \"enu\", \"align\": \"posyaw\", "
      "\"max_gap_s\": 0.25, \"plots\": false, \"plot_formats\": [\"png\"], \"report\": true},\n";
  refused(head + "\"runs\": 3}\n", "runs");
  refused(head + "\"runs\": [{\"dataset\": \"d\"}]}\n", "config");
  std::ofstream(dir + "/plan.json") << head << "\"runs\": []}\n";
  c.jobs = 0;
  try {
    collectComparison(c);
    ADD_FAILURE() << "--jobs 0 collected";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--jobs");
  }
}

}  // namespace
}  // namespace hvio::eval
