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
#include "eval/compare_plan.h"
#include "eval/compare_table.h"
#include "eval/process.h"
#include "eval/sweep.h"
#include "io/atomic_file.h"

namespace hvio::eval {
namespace fs = std::filesystem;
namespace {

using namespace table;  // NOLINT(google-build-using-namespace): the tables' parts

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

// The summary per config (ConfigSummary) as a markdown table.
void writeSummary(std::ostream& out, const std::vector<CompareRow>& rows,
                  const std::string& first) {
  out << "\n## Summary over datasets (medians)\n\n";
  writeMdHeader(
      out, {"config", "runs ok", "initialized"},
      {"ATE change vs " + first, "ATE change 95 % CI", "ATE lower than " + first, "Wilcoxon p"},
      true);
  for (const ConfigSummary& s : summarize(rows)) {
    out << "| " << s.config << " | " << s.ok << '/' << s.runs << " | " << s.initialized << '/'
        << s.runs << " |";
    for (const auto& m : s.medians) out << ' ' << number(m, 3, "n/a") << " |";
    if (s.config == first) {
      out << "  |  |  |  |\n";
      continue;
    }
    out << ' ' << percent(s.median_change_percent) << " | " << interval(s.change_interval) << " | "
        << fmt::format("{}/{}", s.lower, s.paired) << " | " << pValue(s.wilcoxon_p) << " |\n";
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
  if (datasets) writeSummary(out, rows, first);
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

// The runs get this process's -q or -v: `hvio -q compare` quiets its runs too.
std::string logFlag() {
  if (spdlog::get_level() >= spdlog::level::warn) return "-q";
  if (spdlog::get_level() <= spdlog::level::debug) return "-v";
  return "";
}

// Runs `hvio run` as a child process and evaluates its output into RUN_DIR/eval, or records why
// not (compare_plan.h). Touches only its own run's files, so several may run at once.
void executeRun(const ComparePlan& plan, const PlannedRun& run) {
  // A stale run from an earlier try must not be collected in place of a failed one.
  clearRun(run);
  recordStart(run);
  std::string failure;
  const int rc = runProcess(runArgv(plan, run));
  if (rc != 0) {
    failure = fmt::format("hvio run exited with {}", rc);
  } else {
    EvalOptions eval = plan.eval;
    eval.dataset_dir = run.dataset_dir;
    eval.run_dir = run.run_dir;
    eval.out_dir = (fs::path(run.run_dir) / "eval").string();
    eval.command_line = evalArgv(plan, run);  // what the jobs.txt line runs, for report.html
    try {
      evaluateRun(eval);
    } catch (const std::exception& e) {
      // One unreadable run must not lose the other rows.
      failure = std::string("evaluation failed: ") + e.what();
    }
  }
  if (failure.empty()) {
    recordSuccess(run);
    return;
  }
  recordFailure(run, failure);
  spdlog::error("{} on {}: {}", run.config, run.dataset, failure);
}

// Runs plan.runs[i] for every i in `which`, `jobs` at a time, in that order of starting.
void executeRuns(const ComparePlan& plan, const std::vector<size_t>& which, int jobs) {
  forEachParallel(which.size(), jobs, [&](size_t k) {
    const PlannedRun& run = plan.runs[which[k]];
    spdlog::info("[{}/{}] run {} on {}", k + 1, which.size(), run.config, run.dataset);
    executeRun(plan, run);
  });
}

// The rows of every planned run from disk, the tables and the plots.
CompareResult tabulate(const ComparePlan& plan, const TexOptions& tex,
                       const std::vector<std::string>& command_line) {
  CompareResult result;
  for (const PlannedRun& run : plan.runs) {
    result.rows.push_back(collectRow(run));
    if (!result.rows.back().metrics) ++result.failed;
  }
  const fs::path out(plan.out_dir);
  writeComparison(result.rows, plan.out_dir, tex);
  result.compare_tex = (out / "compare.tex").string();
  result.compare_md = (out / "compare.md").string();
  result.compare_csv = (out / "compare.csv").string();
  result.plan_json = (out / "plan.json").string();
  result.jobs_txt = (out / "jobs.txt").string();
  ReportSources sources;
  sources.command_line = command_line;
  // report.html embeds SVG figures: those asked for, else copies drawn into a scratch folder.
  const auto& formats = plan.eval.plot.formats;
  const bool svg = std::find(formats.begin(), formats.end(), "svg") != formats.end();
  const fs::path scratch = out / ".report-figures";
  if (plan.eval.plots && result.failed < result.rows.size()) {
    const bool copy = plan.eval.report && !svg;
    if (copy) {
      fs::remove_all(scratch);
      fs::create_directories(scratch);
    }
    result.plots = plotComparison(plan.eval.plot, plan.out_dir, copy ? scratch.string() : "");
    if (result.plots.warning.empty()) {
      sources.svg_dir = copy ? scratch.string() : plan.out_dir;
    } else {
      sources.plot_warning = result.plots.warning;
    }
  } else if (plan.eval.plots) {
    sources.plot_warning = "no run has an evaluation to plot";
  }
  if (plan.eval.report) {
    writeReport(plan, result.rows, sources);
    result.report_html = (out / "report.html").string();
  }
  fs::remove_all(scratch);
  return result;
}

void checkJobs(int jobs) {
  if (jobs < 1)
    throw InputError("--jobs", 0, "--jobs", fmt::format("must be at least 1, not {}", jobs));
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

void writeComparison(const std::vector<CompareRow>& rows, const std::string& out_dir,
                     const TexOptions& tex) {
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
  writeFileAtomically((dir / "compare.tex").string(),
                      [&](std::ostream& out) { writeTex(out, sorted, tex); });
}

CompareResult runComparison(const CompareOptions& options) {
  if (options.datasets.empty())
    throw InputError("--dataset", 0, "--dataset", "at least one needed");
  if (options.configs.empty()) throw InputError("--config", 0, "--config", "at least one needed");
  if (options.out_dir.empty()) throw InputError("--out", 0, "--out", "required");
  if (options.eval.plots) checkPlotFormats(options.eval.plot.formats);
  checkJobs(options.jobs);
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

  // Every run is planned here, before any starts, and written down for --collect and --resume.
  ComparePlan plan;
  plan.out_dir = fs::absolute(out).lexically_normal().string();
  plan.executable = options.executable == "/proc/self/exe"
                        ? fs::read_symlink(options.executable).string()
                        : fs::absolute(options.executable).lexically_normal().string();
  plan.log_flag = logFlag();
  plan.eval = options.eval;
  const std::vector<std::string> dataset_names = uniqueNames(options.datasets, false);
  const std::vector<std::string> config_names = uniqueNames(options.configs, true);
  for (size_t d = 0; d < options.datasets.size(); ++d) {
    for (size_t c = 0; c < options.configs.size(); ++c) {
      for (const SweepPoint& point : points) {
        PlannedRun run;
        run.dataset = dataset_names[d];
        run.config = config_names[c] + (point.name.empty() ? "" : "@" + point.name);
        run.dataset_dir = fs::absolute(options.datasets[d]).lexically_normal().string();
        run.config_file = fs::absolute(options.configs[c]).lexically_normal().string();
        run.overrides = options.overrides;
        run.overrides.insert(run.overrides.end(), point.overrides.begin(), point.overrides.end());
        run.run_dir =
            (fs::path(plan.out_dir) / "runs" / (run.dataset + "__" + run.config)).string();
        plan.runs.push_back(std::move(run));
      }
    }
  }
  writePlan(plan);
  if (options.plan_only) {
    CompareResult result;
    result.plan_json = (fs::path(plan.out_dir) / "plan.json").string();
    result.jobs_txt = (fs::path(plan.out_dir) / "jobs.txt").string();
    result.planned = plan.runs.size();
    return result;
  }
  std::vector<size_t> all(plan.runs.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = i;
  executeRuns(plan, all, options.jobs);
  return tabulate(plan, options.tex, options.command_line);
}

CompareResult collectComparison(const CollectOptions& options) {
  checkJobs(options.jobs);
  if (!fs::is_directory(options.out_dir)) {
    throw InputError(options.out_dir, 0, "--collect", "folder does not exist");
  }
  ComparePlan plan = readPlan(options.out_dir);
  // The plan's formats, drawn by this hvio's interpreter and script.
  plan.eval.plot.python = options.plot.python;
  plan.eval.plot.script = options.plot.script;
  if (options.resume) {
    std::vector<size_t> missing;
    for (size_t i = 0; i < plan.runs.size(); ++i) {
      if (!collectRow(plan.runs[i]).metrics) missing.push_back(i);
    }
    spdlog::info("resume: {} of {} runs to do", missing.size(), plan.runs.size());
    executeRuns(plan, missing, options.jobs);
  }
  return tabulate(plan, options.tex, options.command_line);
}

}  // namespace hvio::eval
