// report.html of a comparison: everything a colleague needs to read it, in one file.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <spdlog/fmt/fmt.h>

#include "eval/compare_table.h"
#include "eval/html_report.h"

namespace hvio::eval::table {
namespace fs = std::filesystem;
namespace {

using Settings = std::vector<std::pair<std::string, std::string>>;

// Fewer pairs than this cannot reach p < 0.05 in the exact Wilcoxon test (2 / 2^n), and their
// bootstrap interval is little more than the range of the changes.
constexpr size_t kMinPairsForVerdict = 6;

// "higher than", "lower than" or "not distinguishable from" the first config: whether the
// bootstrap 95 % interval of the median change excludes zero, given enough paired datasets.
std::string verdict(const ConfigSummary& s, const std::string& first) {
  if (!s.change_interval || s.paired < kMinPairsForVerdict) {
    return fmt::format("too few paired datasets (fewer than {}) to tell it from {}'s",
                       kMinPairsForVerdict, first);
  }
  if (s.change_interval->low > 0.0)
    return "higher than " + first + "'s beyond the datasets' spread";
  if (s.change_interval->high < 0.0)
    return "lower than " + first + "'s beyond the datasets' spread";
  return "not distinguishable from " + first + "'s (the interval holds 0)";
}

std::string headline(const std::vector<CompareRow>& rows) {
  const std::vector<std::string> configs = configNames(rows);
  const std::vector<std::string> datasets = datasetNames(rows);
  const size_t failed = static_cast<size_t>(
      std::count_if(rows.begin(), rows.end(), [](const CompareRow& r) { return !r.metrics; }));
  std::string out = "<p>" + std::to_string(configs.size()) + " config" +
                    (configs.size() == 1 ? "" : "s") + " on " + std::to_string(datasets.size()) +
                    " dataset" + (datasets.size() == 1 ? "" : "s") + ": " +
                    std::to_string(rows.size()) + " runs, ";
  if (failed == 0) {
    out += "all evaluated.</p>\n";
  } else if (failed == rows.size()) {
    return out + "<strong class=\"failed\">every run failed</strong>: there are no numbers to " +
           "compare; the errors are below.</p>\n";
  } else {
    out += "<strong class=\"failed\">" + std::to_string(failed) + " failed</strong> (below).</p>\n";
  }
  if (configs.empty()) return out;
  const std::string& first = configs.front();
  out += "<ul>\n";
  for (const ConfigSummary& s : summarize(rows)) {
    out += "<li><strong>" + htmlEscape(s.config) + "</strong>: median ATE " +
           number(s.medians[3], 3, "n/a") + " m, drift " + number(s.medians[4], 2, "n/a") + " %";
    if (s.config != first && s.paired > 0) {
      out += htmlEscape(fmt::format(
          "; ATE change against {} {} (95 % CI {}), lower on {} of {}, Wilcoxon p {}: {}", first,
          percent(s.median_change_percent), interval(s.change_interval), s.lower, s.paired,
          pValue(s.wilcoxon_p), verdict(s, first)));
    }
    out += "</li>\n";
  }
  return out + "</ul>\n";
}

std::string failedRuns(const std::vector<CompareRow>& rows) {
  std::string out;
  for (const CompareRow& r : rows) {
    if (r.metrics) continue;
    out += "<li><strong>" + htmlEscape(r.dataset + " / " + r.config) +
           "</strong>: failed: " + htmlEscape(r.failure) + "</li>\n";
  }
  return out.empty()
             ? ""
             : "<h2 class=\"failed\">Failed runs</h2>\n<ul class=\"failed\">\n" + out + "</ul>\n";
}

// compare.md without its title and its list of failed runs (shown above).
std::string tables(const std::string& out_dir) {
  std::ifstream in((fs::path(out_dir) / "compare.md").string());
  std::stringstream md;
  md << in.rdbuf();
  std::string text = md.str();
  const size_t failed = text.find("\n## Failed");
  if (failed != std::string::npos) text.erase(failed);
  if (text.rfind("# Comparison", 0) == 0) text.erase(0, text.find('\n'));
  return "<h2>Tables</h2>\n" + markdownToHtml(text);
}

std::string figures(const std::vector<CompareRow>& rows, const ReportSources& sources) {
  std::string out = "<h2>Figures</h2>\n";
  if (sources.svg_dir.empty()) {
    return out + "<p class=\"note\">No figures: " +
           htmlEscape(sources.plot_warning.empty() ? "plots were not drawn (--no-plots)"
                                                   : sources.plot_warning) +
           ".</p>\n";
  }
  const fs::path dir(sources.svg_dir);
  for (const std::string& d : datasetNames(rows)) {
    const std::string boxes = figureHtml((dir / ("init_boxplots_" + d + ".svg")).string(),
                                         d + ": init-window errors per config (paper Fig. 6)");
    const std::string overlay = figureHtml((dir / ("errors_position_" + d + ".svg")).string(),
                                           d + ": position error over time (Fig. 10)");
    if (boxes.empty() && overlay.empty()) continue;
    out += "<h3>" + htmlEscape(d) + "</h3>\n" + boxes + overlay;
  }
  std::string indicators;
  for (const std::string& c : configNames(rows)) {
    indicators += figureHtml((dir / ("homography_indicator_" + c + ".svg")).string(),
                             c + ": homography indicator on every dataset (eq. 21, Fig. 9)");
  }
  if (!indicators.empty()) out += "<h3>Homography indicator</h3>\n" + indicators;
  return out;
}

// Each config's file, --set and effective settings (run.json's config of its first run that has
// one), and the keys whose value differs from the first config's.
std::string configs(const ComparePlan& plan, const std::vector<CompareRow>& rows) {
  const std::vector<std::string> names = configNames(rows);
  std::map<std::string, Settings> effective;
  std::map<std::string, const PlannedRun*> planned;
  for (const PlannedRun& run : plan.runs) {
    planned.emplace(run.config, &run);
    if (effective[run.config].empty()) {
      effective[run.config] = runConfig((fs::path(run.run_dir) / "run.json").string());
    }
  }
  std::string out = "<h2>Configs</h2>\n";
  const Settings& base = names.empty() ? Settings() : effective[names.front()];
  for (const std::string& name : names) {
    out += "<h3>" + htmlEscape(name) + "</h3>\n";
    if (const auto it = planned.find(name); it != planned.end()) {
      out += "<p><code>" + htmlEscape(it->second->config_file) + "</code>";
      for (const std::string& o : it->second->overrides) {
        out += " <code>--set " + htmlEscape(o) + "</code>";
      }
      out += "</p>\n";
    }
    const Settings& mine = effective[name];
    if (mine.empty()) {
      out +=
          "<p class=\"note\">No run of it wrote run.json: its effective settings are "
          "unknown.</p>\n";
      continue;
    }
    if (name != names.front() && !base.empty()) {
      std::map<std::string, std::pair<std::string, std::string>> diff;
      for (const auto& [k, v] : base) diff[k].first = v;
      for (const auto& [k, v] : mine) diff[k].second = v;
      std::string lines;
      for (const auto& [k, v] : diff) {
        if (v.first == v.second) continue;
        lines += "<tr><td><code>" + htmlEscape(k) + "</code></td><td>" +
                 htmlEscape(v.first.empty() ? "(not set)" : v.first) + "</td><td>" +
                 htmlEscape(v.second.empty() ? "(not set)" : v.second) + "</td></tr>\n";
      }
      out += lines.empty() ? "<p>The same settings as " + htmlEscape(names.front()) + ".</p>\n"
                           : "<table class=\"sortable\">\n<thead><tr><th>differs from " +
                                 htmlEscape(names.front()) + "</th><th>" +
                                 htmlEscape(names.front()) + "</th><th>" + htmlEscape(name) +
                                 "</th></tr></thead>\n<tbody>\n" + lines + "</tbody>\n</table>\n";
    }
    out += "<details><summary>every setting (" + std::to_string(mine.size()) + ")</summary>\n" +
           settingsHtml(mine) + "</details>\n";
  }
  return out;
}

std::string jobs(const ComparePlan& plan) {
  std::string out = "<details><summary>jobs.txt: the command of each of the " +
                    std::to_string(plan.runs.size()) + " runs</summary>\n<pre>";
  for (const PlannedRun& run : plan.runs) out += htmlEscape(jobCommand(plan, run)) + "\n";
  return out + "</pre></details>\n";
}

}  // namespace

void writeReport(const ComparePlan& plan, const std::vector<CompareRow>& rows,
                 const ReportSources& sources) {
  const std::string body = headline(rows) + failedRuns(rows) + tables(plan.out_dir) +
                           figures(rows, sources) + configs(plan, rows) +
                           provenanceHtml(sources.command_line) + jobs(plan);
  writeHtmlPage((fs::path(plan.out_dir) / "report.html").string(), "hvio comparison", body);
}

}  // namespace hvio::eval::table
