// compare.tex: a booktabs table in the layout of the paper's Table 2 (a row per dataset, a column
// group per config), each dataset followed by the change against the first config, then the
// medians and the significance of the ATE change over the datasets.
#include <algorithm>
#include <ostream>

#include <spdlog/fmt/fmt.h>

#include "eval/compare_table.h"

namespace hvio::eval::table {
namespace {

// LaTeX text: the characters LaTeX treats specially, escaped.
std::string texEscape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '\\':
        out += "\\textbackslash{}";
        break;
      case '~':
        out += "\\textasciitilde{}";
        break;
      case '^':
        out += "\\textasciicircum{}";
        break;
      case '&':
      case '%':
      case '$':
      case '#':
      case '_':
      case '{':
      case '}':
        out += '\\';
        out += c;
        break;
      default:
        out += c;
    }
  }
  return out;
}

// The paper's Table 2 columns: init-window RMSE x, y, z, long-term ATE and drift.
constexpr size_t kTexColumns = 5;
constexpr int kTexDecimals[kTexColumns] = {3, 3, 3, 3, 2};

std::string texNumber(const std::optional<double>& v, int decimals, bool bold) {
  if (!v) return "--";
  const std::string text = fmt::format("{:.{}f}", *v, decimals);
  return bold ? "\\textbf{" + text + "}" : text;
}

std::string texPercent(const std::optional<double>& v) {
  return v ? fmt::format("${:+.1f}$", *v) : std::string("--");
}

// The values of one table line, one group of kTexColumns per config (null: no value), written
// with the smallest of each column across the configs in bold (ties all bold, at the printed
// precision).
void writeTexValues(std::ostream& out,
                    const std::vector<std::vector<std::optional<double>>>& groups) {
  std::vector<std::optional<double>> best(kTexColumns);
  for (const auto& g : groups) {
    for (size_t c = 0; c < kTexColumns; ++c) {
      if (!g[c]) continue;
      const double rounded = std::stod(fmt::format("{:.{}f}", *g[c], kTexDecimals[c]));
      if (!best[c] || rounded < *best[c]) best[c] = rounded;
    }
  }
  for (const auto& g : groups) {
    for (size_t c = 0; c < kTexColumns; ++c) {
      const bool is_best =
          g[c] && std::stod(fmt::format("{:.{}f}", *g[c], kTexDecimals[c])) == *best[c];
      out << " & " << texNumber(g[c], kTexDecimals[c], is_best && groups.size() > 1);
    }
  }
  out << " \\\\\n";
}

std::vector<std::optional<double>> texGroup(const CompareValues& v) {
  return {v.init_rmse_x_m, v.init_rmse_y_m, v.init_rmse_z_m, v.ate_rmse_m, v.drift_percent};
}

}  // namespace

void writeTex(std::ostream& out, const std::vector<CompareRow>& rows, const TexOptions& tex) {
  const auto base = baselines(rows);
  const std::vector<std::string> configs = configNames(rows);
  const std::string first = configs.empty() ? "" : configs.front();
  const std::vector<std::string> datasets = datasetNames(rows);
  const auto rowOf = [&](const std::string& dataset, const std::string& config) {
    const auto it = std::find_if(rows.begin(), rows.end(), [&](const CompareRow& r) {
      return r.dataset == dataset && r.config == config;
    });
    return it == rows.end() ? nullptr : &*it;
  };
  const size_t n = configs.size();
  out << "% Written by hvio compare. Needs \\usepackage{booktabs} and \\usepackage{graphicx}.\n"
      << "% Bold: the smallest value of each column among the configs. Changes in % against "
      << texEscape(first) << ", negative: smaller error.\n"
      << "\\begin{table*}[t]\n\\centering\n\\caption{" << tex.caption << "}\n\\label{" << tex.label
      << "}\n\\resizebox{\\textwidth}{!}{%\n\\begin{tabular}{l";
  for (size_t k = 0; k < n; ++k) out << (k ? "@{\\quad}" : "") << "rrrrr";
  out << "}\n\\toprule\n";
  for (const std::string& c : configs) out << " & \\multicolumn{5}{c}{" << texEscape(c) << "}";
  out << " \\\\\n";
  for (size_t k = 0; k < n; ++k) {
    out << "\\cmidrule(lr){" << 2 + 5 * k << '-' << 6 + 5 * k << "}";
  }
  out << "\n";
  for (size_t k = 0; k < n; ++k) out << " & \\multicolumn{3}{c}{init RMSE [m]} & ATE & drift";
  out << " \\\\\nDataset";
  for (size_t k = 0; k < n; ++k) out << " & $x$ & $y$ & $z$ & [m] & [\\%]";
  out << " \\\\\n\\midrule\n";
  for (const std::string& d : datasets) {
    std::vector<std::vector<std::optional<double>>> groups;
    for (const std::string& c : configs) {
      const CompareRow* r = rowOf(d, c);
      groups.push_back(texGroup(compareValues(r ? r->metrics : std::nullopt)));
    }
    out << texEscape(d);
    writeTexValues(out, groups);
    if (n < 2) continue;
    out << "\\quad\\textit{change [\\%]}";
    const auto it = base.find(d);
    for (const std::string& c : configs) {
      const CompareRow* r = rowOf(d, c);
      for (size_t col = 0; col < kTexColumns; ++col) {
        if (c == first || !r) {
          out << " & ";
          continue;
        }
        out << " & " << texPercent(changes(*r, it == base.end() ? nullptr : it->second)[col]);
      }
    }
    out << " \\\\\n";
  }
  if (datasets.size() > 1) {
    const std::vector<ConfigSummary> summaries = summarize(rows);
    std::vector<std::vector<std::optional<double>>> medians;
    for (const ConfigSummary& s : summaries) {
      medians.push_back({s.medians[0], s.medians[1], s.medians[2], s.medians[3], s.medians[4]});
    }
    out << "\\midrule\nMedian";
    writeTexValues(out, medians);
    if (n > 1) {
      out << "ATE change [\\%], 95\\,\\% CI";
      for (const ConfigSummary& s : summaries) {
        out << " & \\multicolumn{5}{c}{";
        if (s.config != first) {
          out << texPercent(s.median_change_percent);
          if (s.change_interval) {
            out << fmt::format(" [${:+.1f}$, ${:+.1f}$]", s.change_interval->low,
                               s.change_interval->high);
          }
        }
        out << "}";
      }
      out << " \\\\\nATE lower, Wilcoxon $p$";
      for (const ConfigSummary& s : summaries) {
        out << " & \\multicolumn{5}{c}{";
        if (s.config != first) {
          out << s.lower << " of " << s.paired;
          if (s.wilcoxon_p) {
            out << (*s.wilcoxon_p < 0.001 ? std::string(", $p < 0.001$")
                                          : fmt::format(", $p = {:.3f}$", *s.wilcoxon_p));
          }
        }
        out << "}";
      }
      out << " \\\\\n";
    }
  }
  out << "\\bottomrule\n\\end{tabular}}\n\\end{table*}\n";
}

}  // namespace hvio::eval::table
