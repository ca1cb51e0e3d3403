#include "eval/compare_table.h"

#include <algorithm>

#include <spdlog/fmt/fmt.h>

#include "core/statistics.h"

namespace hvio::eval::table {

const std::vector<Column>& columns() {
  static const std::vector<Column> kColumns = {
      {"init_rmse_x_m", "init RMSE x", " [m]", &CompareValues::init_rmse_x_m},
      {"init_rmse_y_m", "init RMSE y", " [m]", &CompareValues::init_rmse_y_m},
      {"init_rmse_z_m", "init RMSE z", " [m]", &CompareValues::init_rmse_z_m},
      {"ate_rmse_m", "ATE", " [m]", &CompareValues::ate_rmse_m},
      {"drift_percent", "drift", " [% of distance]", &CompareValues::drift_percent},
      {"max_abs_error_m", "max error", " [m]", &CompareValues::max_abs_error_m},
  };
  return kColumns;
}

std::string number(const std::optional<double>& v, int decimals, const char* missing) {
  return v ? fmt::format("{:.{}f}", *v, decimals) : std::string(missing);
}

std::string percent(const std::optional<double>& v) {
  return v ? fmt::format("{:+.1f} %", *v) : std::string("n/a");
}

std::string status(const CompareRow& row) { return row.metrics ? "ok" : "failed"; }

std::string initialized(const CompareRow& row) {
  if (!row.metrics || !row.metrics->initialized) return "";
  return *row.metrics->initialized ? "yes" : "no";
}

std::map<std::string, const CompareRow*> baselines(const std::vector<CompareRow>& rows) {
  std::map<std::string, const CompareRow*> base;
  if (rows.empty()) return base;
  for (const CompareRow& r : rows) {
    if (r.config == rows.front().config && !base.count(r.dataset)) base[r.dataset] = &r;
  }
  return base;
}

std::vector<std::optional<double>> changes(const CompareRow& row, const CompareRow* base) {
  const CompareValues v = compareValues(row.metrics);
  const CompareValues b = compareValues(base ? base->metrics : std::nullopt);
  std::vector<std::optional<double>> out;
  for (const Column& c : columns()) out.push_back(relativeChangePercent(b.*c.value, v.*c.value));
  return out;
}

std::string interval(const std::optional<Interval>& ci) {
  return ci ? fmt::format("[{:+.1f}, {:+.1f}] %", ci->low, ci->high) : std::string("n/a");
}

std::string pValue(const std::optional<double>& p) {
  if (!p) return "n/a";
  return *p < 0.001 ? std::string("< 0.001") : fmt::format("{:.3f}", *p);
}

std::vector<std::string> configNames(const std::vector<CompareRow>& rows) {
  std::vector<std::string> configs;
  for (const CompareRow& r : rows) {
    if (std::find(configs.begin(), configs.end(), r.config) == configs.end()) {
      configs.push_back(r.config);
    }
  }
  return configs;
}

std::vector<std::string> datasetNames(const std::vector<CompareRow>& rows) {
  std::vector<std::string> datasets;
  for (const CompareRow& r : rows) {
    if (std::find(datasets.begin(), datasets.end(), r.dataset) == datasets.end()) {
      datasets.push_back(r.dataset);
    }
  }
  return datasets;
}

std::vector<ConfigSummary> summarize(const std::vector<CompareRow>& rows) {
  const auto base = baselines(rows);
  const std::string first = rows.empty() ? "" : rows.front().config;
  const auto medianOf = [](const std::vector<double>& v) {
    return v.empty() ? std::optional<double>() : std::optional<double>(sampleMedian(v));
  };
  std::vector<ConfigSummary> summaries;
  for (const std::string& config : configNames(rows)) {
    ConfigSummary s;
    s.config = config;
    std::vector<std::vector<double>> values(columns().size());
    std::vector<double> change_percent, difference_m;
    for (const CompareRow& r : rows) {
      if (r.config != config) continue;
      ++s.runs;
      if (!r.metrics) continue;
      ++s.ok;
      if (r.metrics->initialized.value_or(false)) ++s.initialized;
      const CompareValues v = compareValues(r.metrics);
      for (size_t c = 0; c < columns().size(); ++c) {
        if (v.*columns()[c].value) values[c].push_back(*(v.*columns()[c].value));
      }
      const auto it = base.find(r.dataset);
      if (config == first || it == base.end()) continue;
      const std::optional<double> b = compareValues(it->second->metrics).ate_rmse_m;
      const std::optional<double> change = relativeChangePercent(b, v.ate_rmse_m);
      if (!change) continue;
      change_percent.push_back(*change);
      difference_m.push_back(*v.ate_rmse_m - *b);
      if (*v.ate_rmse_m < *b) ++s.lower;
    }
    for (const std::vector<double>& v : values) s.medians.push_back(medianOf(v));
    s.paired = change_percent.size();
    s.median_change_percent = medianOf(change_percent);
    s.change_interval = bootstrapMedianInterval(change_percent);
    s.wilcoxon_p = wilcoxonSignedRankP(difference_m);
    summaries.push_back(std::move(s));
  }
  return summaries;
}

}  // namespace hvio::eval::table
