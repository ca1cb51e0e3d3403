// Plots drawn by eval/plot.py (matplotlib, Agg) from the files the evaluator wrote, in PNG, PDF
// and/or SVG. Plots are optional: a missing interpreter, matplotlib or script is a warning, never
// an error.
#pragma once

#include <string>
#include <vector>

namespace hvio::eval {

// eval/plot.py as it lies beside an executable: EXE_DIR/plot.py (the build tree, where the build
// copies it beside hvio), else EXE_DIR/../share/hvio/plot.py (`cmake --install`); the first when
// neither exists, for the warning that names it.
std::string findPlotScript(const std::string& executable_path);
// findPlotScript of the running executable (/proc/self/exe).
std::string findPlotScript();

struct PlotOptions {
  // Debian's interpreter: the python3 first on PATH here does not see python3-matplotlib.
  std::string python = "/usr/bin/python3";
  std::string script = findPlotScript();
  std::vector<std::string> formats = {"png"};  // each of png, pdf, svg at most once
};

// The plot formats plot.py draws.
const std::vector<std::string>& plotFormats();
// "png,pdf": the formats as plot.py's --formats and hvio's --plot-format take them.
std::string formatList(const std::vector<std::string>& formats);
// InputError naming --plot-format for no format, an unknown one or one given twice.
void checkPlotFormats(const std::vector<std::string>& formats);

struct PlotResult {
  std::vector<std::string> files;  // written figures, every format, sorted
  std::string warning;             // why there are no plots, empty on success
};

// `plot.py eval OUT_DIR [--run-json RUN_JSON]`: trajectory views, error vs time, init-window
// errors and the homography indicator histogram (when run.json has it).
PlotResult plotEvaluation(const PlotOptions& options, const std::string& out_dir,
                          const std::string& run_json);
// `plot.py compare OUT_DIR`: init-window box plots per config and error vs time per dataset;
// with svg_dir, every figure also as SVG into that folder (for report.html), whatever the formats.
PlotResult plotComparison(const PlotOptions& options, const std::string& out_dir,
                          const std::string& svg_dir = "");

}  // namespace hvio::eval
