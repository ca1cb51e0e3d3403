// Options that `hvio eval` and `hvio compare` share: evaluation frame, alignment, plots.
#pragma once

#include <map>
#include <string>

#include <CLI/CLI.hpp>

#include "eval/evaluate.h"

namespace hvio::app {

inline void addEvalFlags(CLI::App* cmd, eval::EvalOptions* options) {
  const std::map<std::string, eval::EvalFrame> frames = {{"enu", eval::EvalFrame::kEnu},
                                                         {"ned", eval::EvalFrame::kNed}};
  const std::map<std::string, eval::AlignMethod> aligns = {{"posyaw", eval::AlignMethod::kPosYaw},
                                                           {"se3", eval::AlignMethod::kSe3},
                                                           {"sim3", eval::AlignMethod::kSim3},
                                                           {"none", eval::AlignMethod::kNone}};
  cmd->add_option("--frame", options->frame, "evaluation frame at the first RTK fix: enu|ned")
      ->transform(CLI::CheckedTransformer(frames, CLI::ignore_case).description(""))
      ->type_name("enu|ned")
      ->default_str("enu");
  cmd->add_option("--align", options->align,
                  "posyaw (4-DoF on the init window) | se3 | sim3 (Umeyama, whole run) | none")
      ->transform(CLI::CheckedTransformer(aligns, CLI::ignore_case).description(""))
      ->type_name("posyaw|se3|sim3|none")
      ->default_str("posyaw");
  cmd->add_option("--max-gap", options->params.max_gap_s,
                  "largest reference gap (s) bridged by interpolation")
      ->check(CLI::PositiveNumber)
      ->default_val(options->params.max_gap_s);
  cmd->add_flag(
      "--no-plots", [options](int64_t) { options->plots = false; },
      "skip the plots (eval/plot.py)");
  cmd->add_flag(
      "--no-report", [options](int64_t) { options->report = false; },
      "skip report.html (the page that holds the tables, figures and provenance)");
  cmd->add_option("--plot-format", options->plot.formats,
                  "figure formats, comma-separated: png, pdf, svg (default png)")
      ->delimiter(',')
      ->check(CLI::IsMember(eval::plotFormats()))
      ->type_name("png,pdf,svg");
}

}  // namespace hvio::app
