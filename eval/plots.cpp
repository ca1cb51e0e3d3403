#include "eval/plots.h"

#include <algorithm>
#include <filesystem>

#include <spdlog/spdlog.h>

#include "core/error.h"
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
  args.insert(args.end(), {"--formats", formatList(options.formats)});
  const int rc = runProcess(args);
  if (rc != 0) {
    result.warning = "plots skipped: " + options.script + " exited with " + std::to_string(rc);
    spdlog::warn("{}", result.warning);
    return result;
  }
  for (const auto& entry : fs::directory_iterator(out_dir)) {
    const std::string extension = entry.path().extension().string();
    const bool asked = std::any_of(options.formats.begin(), options.formats.end(),
                                   [&](const std::string& f) { return extension == "." + f; });
    if (asked) result.files.push_back(entry.path().string());
  }
  std::sort(result.files.begin(), result.files.end());
  return result;
}

}  // namespace

const std::vector<std::string>& plotFormats() {
  static const std::vector<std::string> kFormats = {"png", "pdf", "svg"};
  return kFormats;
}

std::string formatList(const std::vector<std::string>& formats) {
  std::string list;
  for (const std::string& f : formats) list += (list.empty() ? "" : ",") + f;
  return list;
}

void checkPlotFormats(const std::vector<std::string>& formats) {
  if (formats.empty()) throw InputError("--plot-format", 0, "--plot-format", "no format given");
  for (size_t i = 0; i < formats.size(); ++i) {
    const auto& known = plotFormats();
    if (std::find(known.begin(), known.end(), formats[i]) == known.end()) {
      throw InputError("--plot-format", 0, "--plot-format",
                       "unknown format '" + formats[i] + "' (png, pdf, svg)");
    }
    if (std::find(formats.begin(), formats.begin() + i, formats[i]) != formats.begin() + i) {
      throw InputError("--plot-format", 0, "--plot-format",
                       "format '" + formats[i] + "' given twice");
    }
  }
}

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

PlotResult plotComparison(const PlotOptions& options, const std::string& out_dir,
                          const std::string& svg_dir) {
  std::vector<std::string> args = {"compare", out_dir};
  if (!svg_dir.empty()) args.insert(args.end(), {"--svg-copy", svg_dir});
  return runScript(options, out_dir, args);
}

}  // namespace hvio::eval
