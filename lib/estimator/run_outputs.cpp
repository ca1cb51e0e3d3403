#include "estimator/run_outputs.h"

#include <algorithm>
#include <filesystem>
#include <iomanip>

#include <yaml-cpp/yaml.h>

#include "core/error.h"
#include "core/time.h"
#include "core/version.h"
#include "estimator/failure_detection.h"
#include "io/asl_files.h"
#include "io/atomic_file.h"
#include "io/json.h"
#include "io/staged_directory.h"

namespace hvio::estimator {

constexpr const char* kRunKind = "run";
namespace fs = std::filesystem;

namespace {

// A YAML scalar as the JSON value it reads as: bool, integer, number, else string.
Json scalarToJson(const YAML::Node& node) {
  const std::string& text = node.Scalar();
  if (text == "true" || text == "false") return Json(text == "true");
  try {
    size_t used = 0;
    const long long i = std::stoll(text, &used);
    if (used == text.size()) return Json(static_cast<int64_t>(i));
    const double d = std::stod(text, &used);
    if (used == text.size()) return Json(d);
  } catch (const std::exception&) {
    // Not a number: a string.
  }
  return Json(text);
}

Json yamlToJson(const YAML::Node& node) {
  if (node.IsMap()) {
    Json out = Json::object();
    for (const auto& kv : node) out[kv.first.as<std::string>()] = yamlToJson(kv.second);
    return out;
  }
  if (node.IsSequence()) {
    Json out = Json::array();
    for (const auto& item : node) out.push(yamlToJson(item));
    return out;
  }
  if (node.IsScalar()) return scalarToJson(node);
  return Json();
}

Json vecToJson(const Vec3& v) {
  Json out = Json::array();
  for (int k = 0; k < 3; ++k) out.push(v[k]);
  return out;
}

Json initJson(const InitRecord& init) {
  Json out = Json::object();
  out["method"] = init.method;
  out["start_height_m"] = init.start_height_m;
  out["window_fill"] = init.window_fill;
  out["success"] = init.success;
  out["attempts"] = init.attempts;
  out["last_failure"] = init.last_failure.empty() ? Json() : Json(init.last_failure);
  out["t_ns"] = Json(init.t_ns);
  out["window_t_start_ns"] = Json(init.window_t_start_ns);
  out["window_t_end_ns"] = Json(init.window_t_end_ns);
  out["chosen_solution"] = init.success ? Json(init.chosen_solution) : Json();
  out["scale"] = Json(init.scale);
  out["homography_inliers"] = Json(init.homography_inliers);
  Json indicator = Json::array();
  for (double v : init.homography_indicator) indicator.push(v);
  out["homography_indicator"] = indicator;
  out["scale_eq8_m"] = Json(init.scale_eq8_m);
  out["scale_plane_m"] = Json(init.scale_plane_m);
  out["scale_imu_m"] = Json(init.scale_imu_m);
  out["scale_imu_sigma_m"] = Json(init.scale_imu_sigma_m);
  out["scale_source"] = init.scale_source.empty() ? Json() : Json(init.scale_source);
  out["bias_gyro_before_radps"] =
      init.bias_gyro_before_radps ? vecToJson(*init.bias_gyro_before_radps) : Json();
  out["bias_gyro_radps"] = init.bias_gyro_radps ? vecToJson(*init.bias_gyro_radps) : Json();
  Json pairs = Json::array();
  for (const init::PairDiagnostics& p : init.pairs) {
    Json pair = Json::object();
    pair["homography_inliers"] = p.homography_inliers;
    pair["normal_to_prior_deg"] = Json(p.normal_to_prior_deg);
    pair["rotation_to_gyro_deg"] = p.rotation_to_gyro_deg;
    pairs.push(pair);
  }
  out["pairs"] = pairs;
  return out;
}

Json alignmentJson(const imu::StaticAlignment& a) {
  Json out = Json::object();
  out["t_ns"] = a.state.t_ns;
  out["samples"] = a.num_samples;
  out["at_rest"] = a.at_rest;
  out["gyro_std_radps"] = a.gyro_std_radps;
  out["accel_std_mps2"] = a.accel_std_mps2;
  out["bias_gyro_radps"] = vecToJson(a.state.bias_gyro_radps);
  out["bias_accel_mps2"] = vecToJson(a.state.bias_accel_mps2);
  return out;
}

Json resetsJson(const std::vector<ResetRecord>& resets) {
  Json out = Json::array();
  for (const ResetRecord& r : resets) {
    Json reset = Json::object();
    reset["t_ns"] = r.t_ns;
    reset["last_good_t_ns"] = r.last_good_t_ns;
    Json reasons = Json::array();
    for (const std::string& reason : r.reasons) reasons.push(reason);
    reset["reasons"] = reasons;
    reset["init"] = initJson(r.reinit);
    out.push(reset);
  }
  return out;
}

// Every reason, zeros included, so that a healthy run says so.
Json failureCountsJson(const std::vector<ResetRecord>& resets) {
  Json out = Json::object();
  for (FailureReason reason : kFailureReasons) {
    const std::string name = failureReasonName(reason);
    size_t n = 0;
    for (const ResetRecord& r : resets) {
      n += static_cast<size_t>(std::count(r.reasons.begin(), r.reasons.end(), name));
    }
    out[name] = n;
  }
  return out;
}

}  // namespace

double realTimeFactor(const RunRecord& record, double wall_s) {
  if (!(wall_s > 0.0) || !record.t_first_ns) return 0.0;
  return nsToSeconds(*record.t_last_ns - *record.t_first_ns) / wall_s;
}

void checkRunDirectory(const std::string& out_dir) {
  StagedDirectory::checkReplaceable(out_dir, kRunKind, "--out");
}

void writeFeaturesCsv(const std::string& path, const std::vector<FrameStatsRow>& rows) {
  writeFileAtomically(path, [&](std::ostream& out) {
    // The back end's columns (from sigma_px on) are empty before it runs.
    out << "#timestamp [ns],tracks,new,stereo_matches,coverage,parallax_px,keyframe,"
           "rejected_flow,rejected_ransac,rejected_stereo,sigma_px,sigma_stereo_px,"
           "sigma_stereo_p90_px,sigma_temporal_px,sigma_temporal_p90_px,whitened_median,"
           "whitened_p90,outliers_removed,features_removed,still\n";
    out << std::setprecision(6);
    for (const FrameStatsRow& r : rows) {
      const frontend::FrameStats& s = r.stats;
      out << r.t_ns << ',' << s.tracked << ',' << s.detected << ',' << s.stereo_matches << ','
          << s.coverage << ',' << s.parallax_px << ',' << (s.keyframe ? 1 : 0) << ','
          << s.rejected_flow << ',' << s.rejected_ransac << ',' << s.rejected_stereo << ',';
      if (r.solve) {
        const backend::SolveStats& b = *r.solve;
        if (b.median_sigma_px) out << *b.median_sigma_px;
        out << ',' << b.median_stereo_sigma_px << ',' << b.p90_stereo_sigma_px << ','
            << b.median_temporal_sigma_px << ',' << b.p90_temporal_sigma_px << ','
            << b.median_whitened << ',' << b.p90_whitened << ',' << b.outliers_removed << ','
            << b.features_removed;
      } else {
        out << ",,,,,,,,";
      }
      out << ',' << (r.still ? 1 : 0) << '\n';
    }
  });
}

void writeRunJson(const std::string& path, const RunRecord& record, const RunInfo& info,
                  const Config& config) {
  Json root = Json::object();
  root["version"] = kVersion;
  root["git_revision"] = gitRevision();
  root["dataset"] = info.dataset;
  root["config"] = yamlToJson(config.tree());
  root["config_file"] = info.config_file;
  Json overrides = Json::array();
  for (const std::string& o : info.overrides) overrides.push(o);
  root["config_overrides"] = overrides;

  Json phases = Json::array();
  for (const Phase& p : record.phases) {
    Json phase = Json::object();
    phase["name"] = p.name;
    phase["t_start_ns"] = p.t_start_ns;
    phase["t_end_ns"] = p.t_end_ns;
    phases.push(phase);
  }
  root["phases"] = phases;
  root["init"] = initJson(record.init);
  root["resets"] = resetsJson(record.resets);

  Json counts = Json::object();
  counts["imu_samples"] = record.counts.imu_samples;
  counts["stereo_frames"] = record.counts.stereo_frames;
  counts["rtk_samples"] = record.counts.rtk_samples;
  counts["keyframes"] = record.counts.keyframes;
  counts["still_frames"] = record.counts.still_frames;
  counts["features_detected"] = record.counts.features_detected;
  counts["trajectory_rows"] = record.trajectory.size();
  counts["frames_without_later_imu"] = record.counts.frames_without_later_imu;
  counts["failures"] = failureCountsJson(record.resets);
  counts["resets"] = record.resets.size();
  root["counts"] = counts;
  root["alignment"] = record.alignment ? alignmentJson(*record.alignment) : Json();

  Json timing = Json::object();
  for (const auto& [stage, ms] : record.timing_ms) timing[stage] = ms;
  timing["total"] = info.wall_s * 1e3;
  root["timing_ms"] = timing;
  root["real_time_factor"] = info.wall_s > 0.0 ? Json(realTimeFactor(record, info.wall_s)) : Json();
  writeFileAtomically(path, [&](std::ostream& out) { root.dump(out); });
}

void writeRunDirectory(const std::string& out_dir, const RunRecord& record, const RunInfo& info,
                       const Config& config) {
  StagedDirectory staged(out_dir, kRunKind, "--out");
  const fs::path partial(staged.path());
  writeStateCsv((partial / "trajectory.csv").string(), record.trajectory);
  writeTum((partial / "trajectory.tum").string(), record.trajectory);
  writeFeaturesCsv((partial / "features.csv").string(), record.frame_stats);
  writeRunJson((partial / "run.json").string(), record, info, config);
  staged.commit();
}

}  // namespace hvio::estimator
