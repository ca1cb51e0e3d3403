#include "eval/compare_plan.h"

#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>

#include <spdlog/fmt/fmt.h>

#include "core/error.h"
#include "core/version.h"
#include "eval/process.h"
#include "eval/report.h"
#include "io/atomic_file.h"
#include "io/json.h"
#include "io/yaml_util.h"

namespace hvio::eval {
namespace fs = std::filesystem;
namespace {

constexpr int kPlanFormat = 1;
// What RUN_DIR.failed says from the start of a run until it ends: a run killed with its shell
// (or its `hvio compare`) leaves it behind.
constexpr const char* kUnfinished = "started and did not finish (killed?)";

std::string failurePath(const PlannedRun& run) { return run.run_dir + ".failed"; }
// Where `hvio run --error-file` puts its error message when it fails.
std::string errorPath(const PlannedRun& run) { return run.run_dir + ".error"; }

// "hvio run exited with 137" -> "... 137 (killed by signal 9, Killed)": the shell reports a
// child killed by signal N as 128 + N.
std::string describeFailure(const std::string& line) {
  static const std::regex kExit(".* exited with ([0-9]+)");
  std::smatch m;
  if (!std::regex_match(line, m, kExit)) return line;
  const int status = std::stoi(m[1].str());
  if (status <= 128 || status >= 128 + NSIG) return line;
  return fmt::format("{} (killed by signal {}, {})", line, status - 128, strsignal(status - 128));
}

// Staging folders `hvio run` left beside RUN_DIR (io/staged_directory.h): those of a run that
// was stopped while it wrote its output.
std::vector<fs::path> stagingFolders(const PlannedRun& run) {
  const fs::path dir(run.run_dir);
  const std::string prefix = dir.filename().string() + ".partial-";
  std::vector<fs::path> found;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir.parent_path(), ec)) {
    if (entry.path().filename().string().rfind(prefix, 0) == 0) found.push_back(entry.path());
  }
  return found;
}

std::string text(const YAML::Node& parent, const std::string& key, const std::string& path) {
  return yamlString(requireKey(parent, key, path), key, path);
}

std::vector<std::string> strings(const YAML::Node& parent, const std::string& key,
                                 const std::string& path) {
  const YAML::Node node = requireKey(parent, key, path);
  if (!node.IsSequence()) throw InputError(path, yamlLine(node), key, "is not an array");
  std::vector<std::string> out;
  for (const YAML::Node& item : node) out.push_back(yamlString(item, key, path));
  return out;
}

}  // namespace

std::vector<std::string> evalArgv(const ComparePlan& plan, const PlannedRun& run) {
  std::vector<std::string> argv = {plan.executable};
  if (!plan.log_flag.empty()) argv.push_back(plan.log_flag);
  argv.insert(argv.end(), {"eval", "--dataset", run.dataset_dir, "--run", run.run_dir, "--frame",
                           toString(plan.eval.frame), "--align", toString(plan.eval.align),
                           "--max-gap", fmt::format("{}", plan.eval.params.max_gap_s)});
  if (plan.eval.plots) {
    argv.insert(argv.end(), {"--plot-format", formatList(plan.eval.plot.formats)});
  } else {
    argv.push_back("--no-plots");
  }
  if (!plan.eval.report) argv.push_back("--no-report");
  return argv;
}

std::vector<std::string> runArgv(const ComparePlan& plan, const PlannedRun& run) {
  std::vector<std::string> argv = {plan.executable};
  if (!plan.log_flag.empty()) argv.push_back(plan.log_flag);
  argv.insert(argv.end(), {"run", "--dataset", run.dataset_dir, "--config", run.config_file,
                           "--out", run.run_dir});
  for (const std::string& s : run.overrides) argv.insert(argv.end(), {"--set", s});
  argv.insert(argv.end(), {"--error-file", errorPath(run)});
  return argv;
}

std::string jobCommand(const ComparePlan& plan, const PlannedRun& run) {
  const std::string failed = shellQuote(failurePath(run));
  const auto step = [&](const std::vector<std::string>& argv, const char* name) {
    return fmt::format("{{ {} || {{ rc=$?; echo \"{} exited with $rc\" > {}; exit $rc; }}; }}",
                       shellCommand(argv), name, failed);
  };
  return fmt::format("rm -rf {0} {1} {5} {0}.partial-* && echo {2} > {1} && {3} && {4} && rm {1}",
                     shellQuote(run.run_dir), failed, shellQuote(kUnfinished),
                     step(runArgv(plan, run), "hvio run"), step(evalArgv(plan, run), "hvio eval"),
                     shellQuote(errorPath(run)));
}

void writePlan(const ComparePlan& plan) {
  Json root = Json::object();
  root["hvio_compare_plan"] = kPlanFormat;
  root["version"] = kVersion;
  root["out_dir"] = plan.out_dir;
  root["executable"] = plan.executable;
  root["log_flag"] = plan.log_flag;
  Json& eval = root["eval"];
  eval["frame"] = toString(plan.eval.frame);
  eval["align"] = toString(plan.eval.align);
  eval["max_gap_s"] = plan.eval.params.max_gap_s;
  eval["plots"] = plan.eval.plots;
  eval["report"] = plan.eval.report;
  Json& formats = eval["plot_formats"];
  formats = Json::array();
  for (const std::string& f : plan.eval.plot.formats) formats.push(f);
  Json& runs = root["runs"];
  runs = Json::array();
  for (const PlannedRun& r : plan.runs) {
    Json run = Json::object();
    run["dataset"] = r.dataset;
    run["config"] = r.config;
    run["dataset_dir"] = r.dataset_dir;
    run["config_file"] = r.config_file;
    Json& overrides = run["overrides"];
    overrides = Json::array();
    for (const std::string& s : r.overrides) overrides.push(s);
    run["run_dir"] = r.run_dir;
    runs.push(run);
  }
  const fs::path out(plan.out_dir);
  writeFileAtomically((out / "plan.json").string(),
                      [&](std::ostream& o) { o << root.dump() << '\n'; });
  writeFileAtomically((out / "jobs.txt").string(), [&](std::ostream& o) {
    for (const PlannedRun& r : plan.runs) o << jobCommand(plan, r) << '\n';
  });
}

ComparePlan readPlan(const std::string& out_dir) {
  const std::string path = (fs::path(out_dir) / "plan.json").string();
  if (!fs::is_regular_file(path)) {
    throw InputError(out_dir, 0, "--collect",
                     "not the output of hvio compare (no plan.json in it)");
  }
  const YAML::Node root = loadYamlFile(path);
  if (!root.IsMap() || !root["hvio_compare_plan"]) {
    throw InputError(path, 1, "hvio_compare_plan", "not a plan of hvio compare");
  }
  const int format = yamlInt(root["hvio_compare_plan"], "hvio_compare_plan", path);
  if (format != kPlanFormat) {
    throw InputError(
        path, yamlLine(root["hvio_compare_plan"]), "hvio_compare_plan",
        fmt::format("format {} is not {}, the one this hvio reads", format, kPlanFormat));
  }
  ComparePlan plan;
  plan.out_dir = text(root, "out_dir", path);
  plan.executable = text(root, "executable", path);
  plan.log_flag = text(root, "log_flag", path);
  const YAML::Node eval = requireKey(root, "eval", path);
  plan.eval.frame = readFrame(eval, path);
  plan.eval.align = readAlign(eval, path);
  plan.eval.params.max_gap_s = yamlDouble(requireKey(eval, "max_gap_s", path), "max_gap_s", path);
  plan.eval.plots = yamlBool(requireKey(eval, "plots", path), "plots", path);
  plan.eval.report = yamlBool(requireKey(eval, "report", path), "report", path);
  plan.eval.plot.formats = strings(eval, "plot_formats", path);
  const YAML::Node runs = requireKey(root, "runs", path);
  if (!runs.IsSequence()) throw InputError(path, yamlLine(runs), "runs", "is not an array");
  for (const YAML::Node& r : runs) {
    PlannedRun run;
    run.dataset = text(r, "dataset", path);
    run.config = text(r, "config", path);
    run.dataset_dir = text(r, "dataset_dir", path);
    run.config_file = text(r, "config_file", path);
    run.overrides = strings(r, "overrides", path);
    run.run_dir = text(r, "run_dir", path);
    plan.runs.push_back(std::move(run));
  }
  return plan;
}

void clearRun(const PlannedRun& run) {
  std::error_code ec;
  fs::remove_all(run.run_dir, ec);
  fs::remove(failurePath(run), ec);
  fs::remove(errorPath(run), ec);
  for (const fs::path& p : stagingFolders(run)) fs::remove_all(p, ec);
}

void recordStart(const PlannedRun& run) { recordFailure(run, kUnfinished); }

void recordSuccess(const PlannedRun& run) {
  std::error_code ec;
  fs::remove(failurePath(run), ec);
}

void recordFailure(const PlannedRun& run, const std::string& why) {
  std::string line = why;
  for (char& c : line) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  writeFileAtomically(failurePath(run), [&](std::ostream& out) { out << line << '\n'; });
}

CompareRow collectRow(const PlannedRun& run) {
  CompareRow row;
  row.dataset = run.dataset;
  row.config = run.config;
  row.run_dir = run.run_dir;
  const fs::path eval_dir = fs::path(run.run_dir) / "eval";
  const fs::path metrics = eval_dir / "metrics.json";
  if (fs::is_regular_file(metrics)) {
    try {
      row.metrics = readMetricsJson(metrics.string());
      row.eval_dir = eval_dir.string();
    } catch (const InputError& e) {
      row.failure = std::string("unreadable evaluation: ") + e.what();
    }
    return row;
  }
  if (fs::is_regular_file(failurePath(run))) {
    std::ifstream in(failurePath(run));
    std::string line;
    std::getline(in, line);
    row.failure =
        line.empty() ? "failed (" + failurePath(run) + " is empty)" : describeFailure(line);
    // The message of a run that failed by itself (not one that was killed).
    std::ifstream error(errorPath(run));
    std::string message;
    if (line.rfind("hvio run exited with", 0) == 0 && std::getline(error, message) &&
        !message.empty()) {
      row.failure += ": " + message;
    }
  } else if (fs::is_directory(run.run_dir)) {
    row.failure = "hvio run finished and was not evaluated";
  } else {
    row.failure = "not run";
  }
  return row;
}

}  // namespace hvio::eval
