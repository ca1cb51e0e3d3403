#include "eval/plots.h"

#include <algorithm>
#include <filesystem>

#include <spdlog/spdlog.h>

#include "eval/process.h"

namespace hvio::eval {
namespace fs = std::filesystem;
namespace {

std::string unavailable(const PlotOptions& options) {
  if (!fs::exists(options.python)) return options.python + " not found";
  if (runProcess({options.python, "-c", "import matplotlib, numpy"}, true) != 0) {
    return options.python + " cannot import matplotlib and numpy (Debian: python3-matplotlib)";
  }
  if (!fs::exists(options.script)) return "plot script " + options.script + " not found";
  return "";
}

PlotResult runScript(const PlotOptions& options, const std::string& out_dir,
                     std::vector<std::string> args) {
  PlotResult result;
  const std::string missing = unavailable(options);
  if (!missing.empty()) {
    result.warning = "plots skipped: " + missing;
    spdlog::warn("{}", result.warning);
    return result;
  }
  args.insert(args.begin(), {options.python, options.script});
  const int rc = runProcess(args);
  if (rc != 0) {
    result.warning = "plots skipped: " + options.script + " exited with " + std::to_string(rc);
    spdlog::warn("{}", result.warning);
    return result;
  }
  for (const auto& entry : fs::directory_iterator(out_dir)) {
    if (entry.path().extension() == ".png") result.pngs.push_back(entry.path().string());
  }
  std::sort(result.pngs.begin(), result.pngs.end());
  return result;
}

}  // namespace

std::string findPlotScript(const std::string& executable_path) {
  const fs::path dir = fs::path(executable_path).parent_path();
  const fs::path beside = dir / "plot.py";
  const fs::path installed = (dir / ".." / "share" / "hvio" / "plot.py").lexically_normal();
  if (!fs::exists(beside) && fs::exists(installed)) return installed.string();
  return beside.string();
}

std::string findPlotScript() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return findPlotScript(ec ? std::string("plot.py") : exe.string());
}

PlotResult plotEvaluation(const PlotOptions& options, const std::string& out_dir,
                          const std::string& run_json) {
  std::vector<std::string> args = {"eval", out_dir};
  if (!run_json.empty()) args.insert(args.end(), {"--run-json", run_json});
  return runScript(options, out_dir, args);
}

PlotResult plotComparison(const PlotOptions& options, const std::string& out_dir) {
  return runScript(options, out_dir, {"compare", out_dir});
}

}  // namespace hvio::eval
