// The files `hvio eval` writes: errors.csv, table.md and metrics.json (DESIGN §7 keys plus the
// details that make a number reproducible: reference files, association and alignment).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "eval/alignment.h"
#include "eval/evaluate.h"

namespace hvio::eval {

// One associated estimate row, everything in the output frame F.
struct ErrorRow {
  int64_t t_ns = 0;
  double t_s = 0.0;  // from the start of the estimate
  bool in_init_window = false;
  Vec3 p_ref = Vec3::Zero();      // reference body position
  Vec3 p_est = Vec3::Zero();      // aligned estimated body position
  Vec3 e_p = Vec3::Zero();        // p_est - p_ref
  Mat3 R_ref = Mat3::Identity();  // reference attitude, else the aligned estimate's
  Mat3 R_est = Mat3::Identity();
  std::optional<Vec3> e_v;          // velocity error
  std::optional<Vec3> e_euler_deg;  // roll, pitch, yaw error (NED convention)
};

struct ReportContext {
  std::string reference;
  std::string attitude_reference;  // empty without one
  std::string estimate;
  std::string estimate_format;
  std::string estimate_time_unit;
  int64_t t0_ns = 0;
  double max_gap_s = 0.0;
  size_t estimate_rows = 0;
  size_t associated_rows = 0;
  size_t rows_outside_reference = 0;
  size_t rows_in_gaps = 0;
  std::optional<size_t> rtk_rows;
  std::optional<size_t> rtk_rows_not_fixed;
  std::optional<double> rtk_latency_s;
  std::optional<Vec3> origin_lla;  // latitude deg, longitude deg, altitude m
  Vec3 p_b_point = Vec3::Zero();
  std::string reference_format;
  std::string reference_time_unit;
  std::optional<Vec3> groundtruth_offset_m;
  std::optional<double> groundtruth_offset_residual_m;
  Sim3 alignment;
  std::string fit_window;
  double fit_t_start_s = 0.0;
  double fit_t_end_s = 0.0;
  size_t fit_pairs = 0;
  std::string yaw_from;
  std::optional<double> fit_horizontal_spread_m;  // posyaw only
};

void writeErrorsCsv(const std::string& path, const std::vector<ErrorRow>& rows);
void writeTableMd(const std::string& path, const Metrics& m, const ReportContext& context);
void writeMetricsJson(const std::string& path, const Metrics& m, const ReportContext& context);

// The metrics of a metrics.json that writeMetricsJson wrote, exactly as they were (the report
// context is not read back). Throws InputError naming the file, line and field of what is
// missing or mistyped.
Metrics readMetricsJson(const std::string& path);

// The "frame" and "align" members of a JSON object read with yaml-cpp (metrics.json, plan.json);
// InputError naming the file, line and key for a missing or unknown name.
EvalFrame readFrame(const YAML::Node& parent, const std::string& path);
AlignMethod readAlign(const YAML::Node& parent, const std::string& path);

}  // namespace hvio::eval
