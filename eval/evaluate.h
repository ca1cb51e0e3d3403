// `hvio eval`: a run (or any trajectory file) scored against RTK / ground truth, DESIGN §7.
//
// Order of operations (frames: w = the estimate's world, z up as DESIGN §5; E = local ENU at the
// first RTK-fixed sample; F = the output frame, ENU or NED):
//  1. Reference: RTK-fixed antenna positions p_E_a (GeographicLib LocalCartesian), else the
//     ground-truth body positions; state_groundtruth_estimate0 (the simulator's ENU world)
//     gives attitude and velocity (its positions are moved into E by the translation that best
//     maps its antenna track onto the RTK track; the residual checks that it is ENU).
//  2. Association: the reference is interpolated at every estimate time (linear position, slerp
//     attitude) when the two bracketing reference samples are at most max_gap_s apart.
//  3. Alignment T_E_w, fitted on the point the reference measures: the estimate's antenna
//     p_w_a = p_w_b + R_w_b p_b_a (the lever arm with the estimated attitude) against p_E_a.
//  4. Reference body position p_E_b = p_E_a - R_E_w R_w_b p_b_a, after the alignment (so the
//     lever arm is rotated by the aligned estimated attitude), error e = T_E_w p_w_b - p_E_b.
//  5. Errors and positions re-expressed in F; Euler angles always in NED (paper IV.A).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/types.h"
#include "eval/alignment.h"
#include "eval/geodetic.h"
#include "eval/metrics.h"
#include "eval/plots.h"

namespace hvio::eval {

// Seconds from the start of the estimate (its first timestamp).
struct TimeWindow {
  double t_start_s = 0.0;
  double t_end_s = 0.0;
};

// "T0:T1" in seconds, 0 <= T0 < T1; InputError naming `field` otherwise.
TimeWindow parseTimeWindow(const std::string& text, const std::string& field);

struct EvalParams {
  // RTK at 10 Hz: one missing fix (0.2 s between neighbours) is bridged, two are a gap.
  double max_gap_s = 0.25;
  // posyaw without an init window is fitted on this many seconds from the start.
  double posyaw_fallback_window_s = 10.0;
  // Below this RMS horizontal spread (m) of the fit window (0.3 m is ~1 m of straight travel),
  // posyaw takes its yaw from the reference attitudes when there are any: with 2 cm RTK noise
  // and ~40 poses the position-only yaw is uncertain by 0.02 / (0.3 sqrt(40)) rad ~ 0.6 deg or
  // more, while ground-truth attitude is exact.
  double posyaw_min_spread_m = 0.3;
  std::vector<double> rpe_segments_m;  // empty: 10..50 % of the distance (rpg)
  // Without ground truth the distance runs along the RTK track with its noise kept out
  // (distanceAlongNoisy): a point counts once it is k sigma from the current group, sigma the
  // norm of the rtk0 std columns. For Gaussian noise of 1, 1, 2 cm, |noise| > 3 |sigma| has a
  // probability below 1e-4 per row, so a rig at rest shows no distance.
  double distance_noise_k = 3.0;
  // std columns below this (0 when the receiver gives none) are taken as it: RTK-fixed
  // positions are good to ~1 cm at best.
  double rtk_min_sigma_m = 0.01;
};

struct EvalOptions {
  // Either a dataset and a run folder (trajectory.csv or trajectory.tum, optional run.json) ...
  std::string dataset_dir;
  std::string run_dir;
  // ... or two plain trajectory files (TUM or EuRoC/ASL csv).
  std::string reference_file;
  std::string estimate_file;
  std::string out_dir;  // default: RUN_DIR/eval, or eval/ beside the estimate file
  EvalFrame frame = EvalFrame::kEnu;
  AlignMethod align = AlignMethod::kPosYaw;
  std::optional<TimeWindow> init_window;  // overrides run.json's window
  bool plots = true;
  PlotOptions plot;
  EvalParams params;
  bool report = true;                     // OUT/report.html
  std::vector<std::string> command_line;  // the command that asked for it, for report.html
};

struct WindowMetrics {
  double t_start_s = 0.0;
  double t_end_s = 0.0;
  size_t samples = 0;
  std::optional<AxisRmse> translation_m;
  std::optional<AxisRmse> velocity_mps;
  std::optional<Vec3> euler_deg;  // roll, pitch, yaw RMSE
};

struct LongTermMetrics {
  double t_start_s = 0.0;
  double t_end_s = 0.0;
  double duration_s = 0.0;
  double distance_m = 0.0;
  // What distance_m and the RPE segments run along: "groundtruth" (state_groundtruth_estimate0
  // at the estimate times), "reference_file" (plain files) or "rtk_noise_suppressed".
  std::string distance_source;
  AxisRmse ate_m;
  Vec3 max_abs_error_m = Vec3::Zero();
  double final_drift_m = 0.0;
  std::optional<double> drift_percent;  // null when the reference did not move
  std::vector<RpeSegment> rpe;
};

struct Metrics {
  EvalFrame frame = EvalFrame::kEnu;
  AlignMethod align = AlignMethod::kPosYaw;
  std::optional<WindowMetrics> init_window;
  LongTermMetrics long_term;
  std::optional<bool> initialized;  // null without run.json
  std::optional<double> init_time_s;
  std::optional<std::string> init_method;
  std::optional<double> real_time_factor;
};

struct EvalResult {
  Metrics metrics;
  std::string out_dir;
  std::string metrics_json;  // path
  std::string errors_csv;    // path
  std::string table_md;      // path
  std::string report_html;   // path, empty without
  PlotResult plots;
};

// Evaluates, then writes metrics.json, errors.csv, table.md and, if enabled, the plots into a
// fresh "<out>.partial" folder that replaces the out dir only when all are written, so the out
// dir holds one evaluation, never a mix (writeFolderAtomically). An existing out dir is replaced
// only if it is empty or an earlier eval folder (its metrics.json written by hvio eval); any other
// file or non-empty folder is an InputError before anything is computed. Throws InputError for
// bad or missing input.
EvalResult evaluateRun(const EvalOptions& options);

}  // namespace hvio::eval
