#include "eval/compare.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <ostream>
#include <thread>

#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include "core/error.h"
#include "core/statistics.h"
#include "eval/process.h"
#include "eval/significance.h"
#include "eval/sweep.h"
#include "io/atomic_file.h"

namespace hvio::eval {
namespace fs = std::filesystem;
namespace {

using Getter = std::optional<double> CompareValues::*;

struct Column {
  const char* csv_name;
  const char* md_name;
  const char* unit;
  Getter value;
};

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

// CSV field: quoted when it holds a comma, quote or line break.
std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string quoted = "\"";
  for (const char c : s) {
    if (c == '"') quoted += '"';
    quoted += (c == '\n' || c == '\r') ? ' ' : c;
  }
  return quoted + "\"";
}

std::string status(const CompareRow& row) { return row.metrics ? "ok" : "failed"; }

std::string initialized(const CompareRow& row) {
  if (!row.metrics || !row.metrics->initialized) return "";
  return *row.metrics->initialized ? "yes" : "no";
}

// The first config's row of each dataset.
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

// A markdown table header: the given columns around the metric columns.
void writeMdHeader(std::ostream& out, const std::vector<std::string>& before,
                   const std::vector<std::string>& after, bool units) {
  std::vector<std::string> names = before;
  for (const Column& c : columns()) names.push_back(std::string(c.md_name) + (units ? c.unit : ""));
  names.insert(names.end(), after.begin(), after.end());
  out << '|';
  for (const std::string& n : names) out << ' ' << n << " |";
  out << "\n|";
  for (size_t i = 0; i < names.size(); ++i) out << "---|";
  out << '\n';
}

void writeChanges(std::ostream& out, const std::vector<CompareRow>& rows,
                  const std::map<std::string, const CompareRow*>& base, const std::string& first) {
  out << "\n## Change vs " << first << " (negative: smaller error than " << first << ")\n\n";
  writeMdHeader(out, {"dataset", "config"}, {}, false);
  std::vector<std::string> sentences;
  for (const CompareRow& r : rows) {
    if (r.config == first) continue;
    const auto it = base.find(r.dataset);
    const auto d = changes(r, it == base.end() ? nullptr : it->second);
    out << "| " << r.dataset << " | " << r.config << " |";
    for (const auto& c : d) out << ' ' << percent(c) << " |";
    out << '\n';
    if (d[0] && d[1] && d[2]) {
      sentences.push_back(fmt::format(
          "- {} on {}: init-window RMSE {:+.1f} %, {:+.1f} % and {:+.1f} % in x, y and z vs {}; "
          "long-term ATE {}",
          r.config, r.dataset, *d[0], *d[1], *d[2], first, percent(d[3])));
    }
  }
  if (!sentences.empty()) out << '\n';
  for (const std::string& s : sentences) out << s << '\n';
}

// "[low, high] %" of an interval of changes in %.
std::string interval(const std::optional<Interval>& ci) {
  return ci ? fmt::format("[{:+.1f}, {:+.1f}] %", ci->low, ci->high) : std::string("n/a");
}

std::string pValue(const std::optional<double>& p) {
  if (!p) return "n/a";
  return *p < 0.001 ? std::string("< 0.001") : fmt::format("{:.3f}", *p);
}

// One line per config over all datasets: how often it ran and initialized, the median of each
// metric, and against the first config on the datasets where both have an ATE: the median change
// with its bootstrap 95 % interval, on how many it was lower and the Wilcoxon signed-rank p of the
// paired ATE differences (eval/significance.h). With several seeds of a scenario this says
// whether a difference is systematic or one dataset's luck.
void writeSummary(std::ostream& out, const std::vector<CompareRow>& rows,
                  const std::map<std::string, const CompareRow*>& base, const std::string& first) {
  std::vector<std::string> configs;
  for (const CompareRow& r : rows) {
    if (std::find(configs.begin(), configs.end(), r.config) == configs.end()) {
      configs.push_back(r.config);
    }
  }
  out << "\n## Summary over datasets (medians)\n\n";
  writeMdHeader(
      out, {"config", "runs ok", "initialized"},
      {"ATE change vs " + first, "ATE change 95 % CI", "ATE lower than " + first, "Wilcoxon p"},
      true);
  const auto medianOf = [](const std::vector<double>& v) {
    return v.empty() ? std::optional<double>() : std::optional<double>(median(v));
  };
  for (const std::string& config : configs) {
    size_t runs = 0, ok = 0, initialized_runs = 0, lower = 0;
    std::vector<std::vector<double>> values(columns().size());
    std::vector<double> change_percent, difference_m;
    for (const CompareRow& r : rows) {
      if (r.config != config) continue;
      ++runs;
      if (!r.metrics) continue;
      ++ok;
      if (r.metrics->initialized.value_or(false)) ++initialized_runs;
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
      if (*v.ate_rmse_m < *b) ++lower;
    }
    out << "| " << config << " | " << ok << '/' << runs << " | " << initialized_runs << '/' << runs
        << " |";
    for (const std::vector<double>& v : values) out << ' ' << number(medianOf(v), 3, "n/a") << " |";
    if (config == first) {
      out << "  |  |  |  |\n";
      continue;
    }
    out << ' ' << percent(medianOf(change_percent)) << " | "
        << interval(bootstrapMedianInterval(change_percent)) << " | "
        << fmt::format("{}/{}", lower, change_percent.size()) << " | "
        << pValue(wilcoxonSignedRankP(difference_m)) << " |\n";
  }
}

void writeMd(std::ostream& out, const std::vector<CompareRow>& rows) {
  const auto base = baselines(rows);
  const std::string first = rows.empty() ? "" : rows.front().config;
  out << "# Comparison\n\n";
  writeMdHeader(out, {"dataset", "config", "status", "initialized", "init time [s]"},
                {"real-time factor"}, true);
  for (const CompareRow& r : rows) {
    const CompareValues v = compareValues(r.metrics);
    out << "| " << r.dataset << " | " << r.config << " | " << status(r) << " | "
        << (initialized(r).empty() ? "n/a" : initialized(r)) << " | "
        << number(r.metrics ? r.metrics->init_time_s : std::nullopt, 2, "n/a") << " |";
    for (const Column& c : columns()) out << ' ' << number(v.*c.value, 3, "n/a") << " |";
    out << ' ' << number(r.metrics ? r.metrics->real_time_factor : std::nullopt, 2, "n/a")
        << " |\n";
  }
  const bool several =
      std::any_of(rows.begin(), rows.end(), [&](const CompareRow& r) { return r.config != first; });
  if (several) writeChanges(out, rows, base, first);
  const bool datasets = std::any_of(rows.begin(), rows.end(), [&](const CompareRow& r) {
    return r.dataset != rows.front().dataset;
  });
  if (datasets) writeSummary(out, rows, base, first);
  bool any_failed = false;
  for (const CompareRow& r : rows) {
    if (r.metrics) continue;
    if (!any_failed) out << "\n## Failed\n\n";
    any_failed = true;
    out << "- " << r.dataset << " / " << r.config << ": " << r.failure << '\n';
  }
}

void writeCsv(std::ostream& out, const std::vector<CompareRow>& rows) {
  const auto base = baselines(rows);
  out << "dataset,config,status,initialized,init_time_s";
  for (const Column& c : columns()) out << ',' << c.csv_name;
  out << ",real_time_factor";
  for (const Column& c : columns()) out << ",change_" << c.csv_name << "_percent";
  out << ",run_dir,eval_dir,failure\n";
  for (const CompareRow& r : rows) {
    const CompareValues v = compareValues(r.metrics);
    out << csvField(r.dataset) << ',' << csvField(r.config) << ',' << status(r) << ','
        << initialized(r) << ','
        << number(r.metrics ? r.metrics->init_time_s : std::nullopt, 6, "");
    for (const Column& c : columns()) out << ',' << number(v.*c.value, 6, "");
    out << ',' << number(r.metrics ? r.metrics->real_time_factor : std::nullopt, 6, "");
    const auto it = base.find(r.dataset);
    for (const auto& c : changes(r, it == base.end() ? nullptr : it->second)) {
      out << ',' << number(c, 3, "");
    }
    out << ',' << csvField(r.run_dir) << ',' << csvField(r.eval_dir) << ',' << csvField(r.failure)
        << '\n';
  }
}

std::string shortName(const std::string& path, bool stem) {
  fs::path p = fs::path(path).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  if (!stem && p.filename() == "mav0" && p.has_parent_path()) p = p.parent_path();
  return (stem ? p.stem() : p.filename()).string();
}

// Short names for paths, made unique with a numeric suffix ("takeoff", "takeoff_2").
std::vector<std::string> uniqueNames(const std::vector<std::string>& paths, bool stem) {
  std::vector<std::string> names;
  for (const std::string& path : paths) {
    const std::string base = shortName(path, stem);
    std::string name = base;
    for (int k = 2; std::find(names.begin(), names.end(), name) != names.end(); ++k) {
      name = base + "_" + std::to_string(k);
    }
    names.push_back(name);
  }
  return names;
}

// One (dataset, config) run: what to start, and its row once done.
struct PlannedRun {
  std::string dataset_dir;
  std::vector<std::string> argv;
  CompareRow row;
};

std::vector<std::string> runArguments(const std::string& executable, const std::string& dataset,
                                      const std::string& config, const std::string& run_dir,
                                      const std::vector<std::string>& overrides) {
  std::vector<std::string> argv = {executable};
  // The run gets this process's -q or -v: `hvio -q compare` quiets its runs too.
  if (spdlog::get_level() >= spdlog::level::warn) {
    argv.push_back("-q");
  } else if (spdlog::get_level() <= spdlog::level::debug) {
    argv.push_back("-v");
  }
  argv.insert(argv.end(), {"run", "--dataset", dataset, "--config", config, "--out", run_dir});
  for (const std::string& s : overrides) argv.insert(argv.end(), {"--set", s});
  return argv;
}

// Runs `hvio run` as a child process and evaluates its output into run->row. Touches only its
// own run folder, so several may run at once.
void executeRun(const EvalOptions& eval_options, PlannedRun* run) {
  CompareRow& row = run->row;
  std::error_code ec;
  // A stale run from an earlier comparison must not be evaluated in place of a failed one.
  fs::remove_all(row.run_dir, ec);
  const int rc = runProcess(run->argv);
  if (rc != 0) {
    row.failure = fmt::format("hvio run exited with {}", rc);
  } else {
    EvalOptions eval = eval_options;
    eval.dataset_dir = run->dataset_dir;
    eval.run_dir = row.run_dir;
    eval.out_dir = (fs::path(row.run_dir) / "eval").string();
    try {
      row.metrics = evaluateRun(eval).metrics;
      row.eval_dir = eval.out_dir;
    } catch (const std::exception& e) {
      // One unreadable run must not lose the other rows.
      row.failure = std::string("evaluation failed: ") + e.what();
    }
  }
  if (!row.metrics) spdlog::error("{} on {}: {}", row.config, row.dataset, row.failure);
}

// Every config with --set, then with each swept value, as its run will load it, so that a bad
// config or sweep stops the comparison before its first run. A sweep's value is checked on its
// own (the keys of several sweeps are distinct, their values independent).
void checkConfigs(const CompareOptions& options, const std::vector<Sweep>& sweeps) {
  for (const std::string& config : options.configs) {
    options.check_config(config, options.overrides);
    for (const Sweep& sweep : sweeps) {
      for (const std::string& value : sweep.values) {
        std::vector<std::string> overrides = options.overrides;
        overrides.push_back(sweep.key + "=" + value);
        try {
          options.check_config(config, overrides);
        } catch (const InputError& e) {
          throw InputError("--sweep", 0, sweep.key,
                           "value '" + value + "' with " + config + ": " + e.what());
        }
      }
    }
  }
}

// Calls task(i) for every i in [0, count) on up to `jobs` threads (this one among them), each
// taking the next index when it is done with one. The first exception a task throws is rethrown
// here once every thread has stopped.
void forEachParallel(size_t count, int jobs, const std::function<void(size_t)>& task) {
  std::atomic<size_t> next{0};
  std::mutex error_mutex;
  std::exception_ptr error;
  const auto work = [&] {
    for (size_t i = next++; i < count; i = next++) {
      try {
        task(i);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
      }
    }
  };
  const size_t threads = std::min(count, static_cast<size_t>(jobs));
  std::vector<std::thread> helpers;
  for (size_t t = 1; t < threads; ++t) helpers.emplace_back(work);
  work();
  for (std::thread& t : helpers) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace

CompareValues compareValues(const std::optional<Metrics>& metrics) {
  CompareValues v;
  if (!metrics) return v;
  if (metrics->init_window && metrics->init_window->translation_m) {
    const AxisRmse& t = *metrics->init_window->translation_m;
    v.init_rmse_x_m = t.x;
    v.init_rmse_y_m = t.y;
    v.init_rmse_z_m = t.z;
  }
  v.ate_rmse_m = metrics->long_term.ate_m.norm;
  v.drift_percent = metrics->long_term.drift_percent;
  v.max_abs_error_m = metrics->long_term.max_abs_error_m.maxCoeff();
  return v;
}

std::optional<double> relativeChangePercent(const std::optional<double>& base,
                                            const std::optional<double>& value) {
  if (!base || !value || *base == 0.0) return std::nullopt;
  return 100.0 * (*value - *base) / *base;
}

void writeComparison(const std::vector<CompareRow>& rows, const std::string& out_dir) {
  std::vector<CompareRow> sorted = rows;
  // Group by dataset in first-seen order, keeping the config order within each dataset.
  std::vector<std::string> order;
  for (const CompareRow& r : rows) {
    if (std::find(order.begin(), order.end(), r.dataset) == order.end()) order.push_back(r.dataset);
  }
  std::stable_sort(sorted.begin(), sorted.end(), [&](const CompareRow& a, const CompareRow& b) {
    return std::find(order.begin(), order.end(), a.dataset) <
           std::find(order.begin(), order.end(), b.dataset);
  });
  const fs::path dir(out_dir);
  writeFileAtomically((dir / "compare.csv").string(),
                      [&](std::ostream& out) { writeCsv(out, sorted); });
  writeFileAtomically((dir / "compare.md").string(),
                      [&](std::ostream& out) { writeMd(out, sorted); });
}

CompareResult runComparison(const CompareOptions& options) {
  if (options.datasets.empty())
    throw InputError("--dataset", 0, "--dataset", "at least one needed");
  if (options.configs.empty()) throw InputError("--config", 0, "--config", "at least one needed");
  if (options.out_dir.empty()) throw InputError("--out", 0, "--out", "required");
  if (options.jobs < 1) {
    throw InputError("--jobs", 0, "--jobs",
                     "must be at least 1, not " + std::to_string(options.jobs));
  }
  for (const std::string& c : options.configs) {
    if (!fs::is_regular_file(c)) throw InputError(c, 0, "--config", "config file does not exist");
  }
  for (const std::string& d : options.datasets) {
    if (!fs::is_directory(d)) throw InputError(d, 0, "--dataset", "dataset folder does not exist");
  }
  std::vector<Sweep> sweeps;
  for (const std::string& s : options.sweeps) sweeps.push_back(parseSweep(s));
  const std::vector<SweepPoint> points = sweepPoints(sweeps);
  if (options.check_config) checkConfigs(options, sweeps);
  const fs::path out(options.out_dir);
  std::error_code ec;
  fs::create_directories(out / "runs", ec);
  if (ec) throw InputError(options.out_dir, 0, "--out", "cannot create: " + ec.message());

  // Every run is planned here, on this thread, so that the workers only fill in their own row.
  const std::vector<std::string> dataset_names = uniqueNames(options.datasets, false);
  const std::vector<std::string> config_names = uniqueNames(options.configs, true);
  std::vector<PlannedRun> plan;
  for (size_t d = 0; d < options.datasets.size(); ++d) {
    for (size_t c = 0; c < options.configs.size(); ++c) {
      for (const SweepPoint& point : points) {
        PlannedRun run;
        run.dataset_dir = options.datasets[d];
        run.row.dataset = dataset_names[d];
        run.row.config = config_names[c] + (point.name.empty() ? "" : "@" + point.name);
        run.row.run_dir = (out / "runs" / (run.row.dataset + "__" + run.row.config)).string();
        std::vector<std::string> overrides = options.overrides;
        overrides.insert(overrides.end(), point.overrides.begin(), point.overrides.end());
        run.argv = runArguments(options.executable, run.dataset_dir, options.configs[c],
                                run.row.run_dir, overrides);
        plan.push_back(std::move(run));
      }
    }
  }

  // The workers take the runs in plan order: i + 1 counts them as they start.
  forEachParallel(plan.size(), options.jobs, [&](size_t i) {
    PlannedRun& run = plan[i];
    spdlog::info("[{}/{}] run {} on {}", i + 1, plan.size(), run.row.config, run.row.dataset);
    executeRun(options.eval, &run);
  });

  CompareResult result;
  for (PlannedRun& run : plan) {
    if (!run.row.metrics) ++result.failed;
    result.rows.push_back(std::move(run.row));
  }
  writeComparison(result.rows, options.out_dir);
  result.compare_md = (out / "compare.md").string();
  result.compare_csv = (out / "compare.csv").string();
  if (options.eval.plots && result.failed < result.rows.size()) {
    result.plots = plotComparison(options.eval.plot, options.out_dir);
  }
  return result;
}

}  // namespace hvio::eval
