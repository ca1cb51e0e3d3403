// The parts of report.html: markdown as hvio writes it, figures as data URIs, shell quoting,
// the run's settings and the provenance.
#include "eval/html_report.h"
#include "eval/process.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/version.h"
#include "test_utils.h"

namespace hvio::eval {
namespace {

TEST(HtmlReport, MarkdownTablesBecomeSortableTables) {
  const std::string html = markdownToHtml(
      "# Evaluation\n\n- estimate: `a<b.csv`\n- frame: enu\n\n"
      "| RMSE | x | y |\n|---|---|---|\n| init [m] | 0.069 | n/a |\n| long | +1.5 % | |\n\n"
      "Two lines\nof text.\n");
  EXPECT_NE(html.find("<h2>Evaluation</h2>"), std::string::npos) << html;
  EXPECT_NE(html.find("<ul>\n<li>estimate: <code>a&lt;b.csv</code></li>\n<li>frame: enu</li>"),
            std::string::npos)
      << html;
  EXPECT_NE(html.find("<table class=\"sortable\">\n<thead><tr><th>RMSE</th><th>x</th><th>y</th>"
                      "</tr></thead>"),
            std::string::npos)
      << html;
  // The separator line is no row; numbers are right-aligned cells; the empty last cell stays.
  EXPECT_NE(html.find("<tr><td>init [m]</td><td class=\"num\">0.069</td><td>n/a</td></tr>\n"
                      "<tr><td>long</td><td class=\"num\">+1.5 %</td><td></td></tr>"),
            std::string::npos)
      << html;
  EXPECT_EQ(html.find("---"), std::string::npos) << html;
  EXPECT_NE(html.find("<p>Two lines of text.</p>"), std::string::npos) << html;
}

TEST(HtmlReport, FigureIsADataUriOfTheFile) {
  const hvio::test::TempDir tmp;
  std::ofstream(tmp.path() + "/a.svg") << "<svg id=\"a\">\n50% #a</svg>";
  std::ofstream(tmp.path() + "/b.png") << "Ma";
  EXPECT_NE(figureHtml(tmp.path() + "/a.svg", "x & y")
                .find("<img alt=\"x &amp; y\" src=\"data:image/svg+xml,<svg id=&quot;a&quot;>"
                      " 50%25 %23a</svg>\">"),
            std::string::npos);
  EXPECT_NE(figureHtml(tmp.path() + "/b.png", "b").find("src=\"data:image/png;base64,TWE=\""),
            std::string::npos);
  EXPECT_EQ(figureHtml(tmp.path() + "/missing.svg", "c"), "");
}

TEST(Process, ShellCommandQuotesWhatTheShellWouldSplit) {
  EXPECT_EQ(shellCommand({"hvio", "compare", "--set", "a.b=1", "--caption", "It's $x"}),
            "hvio compare --set a.b=1 --caption 'It'\\''s $x'");
  EXPECT_EQ(shellCommand({"a", ""}), "a ''");
}

TEST(HtmlReport, RunConfigIsFlattenedAndSorted) {
  const hvio::test::TempDir tmp;
  std::ofstream(tmp.path() + "/run.json")
      << R"({"version": "x", "config": {"estimator": {"init": {"method": "pnp"}, "list": [1, 2]},)"
      << R"( "a": 0.5}})";
  using Settings = std::vector<std::pair<std::string, std::string>>;
  EXPECT_EQ(
      runConfig(tmp.path() + "/run.json"),
      (Settings{{"a", "0.5"}, {"estimator.init.method", "pnp"}, {"estimator.list", "[1, 2]"}}));
  EXPECT_TRUE(runConfig(tmp.path() + "/missing.json").empty());
  std::ofstream(tmp.path() + "/bad.json") << "{\"config\": [";
  EXPECT_TRUE(runConfig(tmp.path() + "/bad.json").empty());
}

TEST(HtmlReport, PageHoldsTheProvenance) {
  const hvio::test::TempDir tmp;
  const std::string path = tmp.path() + "/report.html";
  writeHtmlPage(path, "T <1>", provenanceHtml({"hvio", "eval", "--run", "a b"}));
  const std::string html = hvio::test::readText(path);
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("<title>T &lt;1&gt;</title>"), std::string::npos);
  EXPECT_NE(html.find("\nhvio eval --run &#39;a b&#39;</pre>"), std::string::npos) << html;
  EXPECT_NE(html.find("<pre>cd " + std::filesystem::current_path().string()), std::string::npos);
  EXPECT_NE(html.find(std::string(kVersion) + " (git " + gitRevision() + ")"), std::string::npos);
  EXPECT_NE(html.find(" UTC</td>"), std::string::npos);
  EXPECT_NE(html.find("cores"), std::string::npos);
}

}  // namespace
}  // namespace hvio::eval
