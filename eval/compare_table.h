// What compare.md, compare.tex and report.html share: the metric columns, the number formats,
// each row's change against the first config and the summary per config over the datasets.
#pragma once

#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "eval/compare.h"
#include "eval/compare_plan.h"
#include "eval/significance.h"

namespace hvio::eval::table {

using Getter = std::optional<double> CompareValues::*;

struct Column {
  const char* csv_name;
  const char* md_name;
  const char* unit;
  Getter value;
};

// init RMSE x, y, z, ATE, drift, max error: the metric columns of every table, in order.
const std::vector<Column>& columns();

// v with `decimals` decimals, `missing` for null.
std::string number(const std::optional<double>& v, int decimals, const char* missing);
// "+12.3 %", "n/a" for null.
std::string percent(const std::optional<double>& v);
// "[low, high] %" of an interval of changes in %, "n/a" for null.
std::string interval(const std::optional<Interval>& ci);
// A p-value with 3 decimals, "< 0.001" below, "n/a" for null.
std::string pValue(const std::optional<double>& p);

std::string status(const CompareRow& row);       // "ok" or "failed"
std::string initialized(const CompareRow& row);  // "yes", "no", or "" without run.json

// The first config's row of each dataset.
std::map<std::string, const CompareRow*> baselines(const std::vector<CompareRow>& rows);
// The change in % of each column against base (null: no base or no value).
std::vector<std::optional<double>> changes(const CompareRow& row, const CompareRow* base);
// The configs and the datasets in first-seen order.
std::vector<std::string> configNames(const std::vector<CompareRow>& rows);
std::vector<std::string> datasetNames(const std::vector<CompareRow>& rows);

// One config over all datasets: how often it ran and initialized, the median of each metric, and
// against the first config on the datasets where both have an ATE: the median change with its
// bootstrap 95 % interval, on how many it was lower and the Wilcoxon signed-rank p of the paired
// ATE differences (eval/significance.h). With several seeds of a scenario this says whether a
// difference is systematic or one dataset's luck.
struct ConfigSummary {
  std::string config;
  size_t runs = 0, ok = 0, initialized = 0, lower = 0, paired = 0;
  std::vector<std::optional<double>> medians;  // per column
  std::optional<double> median_change_percent;
  std::optional<Interval> change_interval;
  std::optional<double> wilcoxon_p;
};

// Every config's summary, in first-seen order.
std::vector<ConfigSummary> summarize(const std::vector<CompareRow>& rows);

// What report.html shows besides the rows and the plan.
struct ReportSources {
  std::vector<std::string> command_line;  // the `hvio compare` that made or collected the output
  std::string svg_dir;                    // the comparison's figures as SVG, empty: none drawn
  std::string plot_warning;               // why there are no figures
};

// OUT/report.html (compare_report.cpp): the headline, failed runs with their error, compare.md's
// tables, the figures per dataset and per config, each config's settings and how they differ
// from the first config's, and how the output was made.
void writeReport(const ComparePlan& plan, const std::vector<CompareRow>& rows,
                 const ReportSources& sources);

// compare.tex (compare_tex.cpp, layout in eval/README.md "LaTeX table").
void writeTex(std::ostream& out, const std::vector<CompareRow>& rows, const TexOptions& tex);

}  // namespace hvio::eval::table
