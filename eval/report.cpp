#include "eval/report.h"

#include <cmath>
#include <iomanip>
#include <ostream>

#include <spdlog/fmt/fmt.h>

#include "core/error.h"
#include "core/time.h"
#include "io/atomic_file.h"
#include "io/json.h"
#include "io/yaml_util.h"

namespace hvio::eval {
namespace {

Json axisJson(const std::optional<AxisRmse>& r) {
  if (!r) return Json();
  Json j = Json::object();
  j["x"] = r->x;
  j["y"] = r->y;
  j["z"] = r->z;
  j["norm"] = r->norm;
  return j;
}

Json vecJson(const Vec3& v, const char* a, const char* b, const char* c) {
  Json j = Json::object();
  j[a] = v.x();
  j[b] = v.y();
  j[c] = v.z();
  return j;
}

Json optionalVecJson(const std::optional<Vec3>& v, const char* a, const char* b, const char* c) {
  return v ? vecJson(*v, a, b, c) : Json();
}

void writeVec(std::ostream& out, const std::optional<Vec3>& v) {
  for (int i = 0; i < 3; ++i) {
    out << ',';
    if (v) {
      out << (*v)(i);
    } else {
      out << "nan";
    }
  }
}

std::string cell(const std::optional<double>& v, int decimals) {
  return v ? fmt::format("{:.{}f}", *v, decimals) : "n/a";
}

std::string axisCells(const std::optional<AxisRmse>& r, int decimals) {
  if (!r) return "n/a | n/a | n/a | n/a";
  return fmt::format("{:.{}f} | {:.{}f} | {:.{}f} | {:.{}f}", r->x, decimals, r->y, decimals, r->z,
                     decimals, r->norm, decimals);
}

std::string frameAxes(EvalFrame frame) {
  return frame == EvalFrame::kNed ? "x north, y east, z down" : "x east, y north, z up";
}

}  // namespace

void writeErrorsCsv(const std::string& path, const std::vector<ErrorRow>& rows) {
  writeFileAtomically(path, [&](std::ostream& out) {
    out << "#t [s],timestamp [ns],in_init_window,p_ref_x [m],p_ref_y [m],p_ref_z [m],p_est_x [m],"
           "p_est_y [m],p_est_z [m],e_x [m],e_y [m],e_z [m],e_norm [m],e_vx [m s^-1],"
           "e_vy [m s^-1],e_vz [m s^-1],e_roll [deg],e_pitch [deg],e_yaw [deg]\n";
    out << std::setprecision(9);
    for (const ErrorRow& r : rows) {
      out << std::fixed << std::setprecision(9) << r.t_s << std::defaultfloat << ',' << r.t_ns
          << ',' << (r.in_init_window ? 1 : 0);
      writeVec(out, r.p_ref);
      writeVec(out, r.p_est);
      writeVec(out, r.e_p);
      out << ',' << r.e_p.norm();
      writeVec(out, r.e_v);
      writeVec(out, r.e_euler_deg);
      out << '\n';
    }
  });
}

void writeTableMd(const std::string& path, const Metrics& m, const ReportContext& c) {
  writeFileAtomically(path, [&](std::ostream& out) {
    const LongTermMetrics& lt = m.long_term;
    out << "# Evaluation\n\n";
    out << "- estimate: `" << c.estimate << "`\n";
    out << "- reference: `" << c.reference << "`";
    if (!c.attitude_reference.empty() && c.attitude_reference != c.reference) {
      out << ", attitude and velocity: `" << c.attitude_reference << "`";
    }
    out << "\n";
    out << fmt::format("- frame: {} ({}), align: {} (fitted on {}, {:.2f}..{:.2f} s, {} poses)\n\n",
                       toString(m.frame), frameAxes(m.frame), toString(m.align), c.fit_window,
                       c.fit_t_start_s, c.fit_t_end_s, c.fit_pairs);
    out << "| RMSE | x | y | z | norm |\n|---|---|---|---|---|\n";
    if (m.init_window) {
      const WindowMetrics& w = *m.init_window;
      out << fmt::format("| init window {:.2f}..{:.2f} s, translation [m] | {} |\n", w.t_start_s,
                         w.t_end_s, axisCells(w.translation_m, 3));
      out << "| init window, velocity [m/s] | " << axisCells(w.velocity_mps, 3) << " |\n";
    } else {
      out << "| init window | n/a | n/a | n/a | n/a |\n";
    }
    out << "| long term, translation (ATE) [m] | " << axisCells(lt.ate_m, 3) << " |\n";
    out << fmt::format("| long term, max abs error [m] | {:.3f} | {:.3f} | {:.3f} | |\n\n",
                       lt.max_abs_error_m.x(), lt.max_abs_error_m.y(), lt.max_abs_error_m.z());
    out << "| init window RMSE [deg] | roll | pitch | yaw |\n|---|---|---|---|\n";
    const std::optional<Vec3> euler =
        m.init_window ? m.init_window->euler_deg : std::optional<Vec3>();
    out << "| Euler angles (NED) | "
        << (euler ? fmt::format("{:.3f} | {:.3f} | {:.3f}", euler->x(), euler->y(), euler->z())
                  : std::string("n/a | n/a | n/a"))
        << " |\n\n";
    out << "| duration [s] | distance [m] | final drift [m] | drift [% of distance] | initialized "
           "| init time [s] |\n|---|---|---|---|---|---|\n";
    out << fmt::format(
        "| {:.1f} | {:.2f} ({}) | {:.3f} | {} | {} | {} |\n\n", lt.duration_s, lt.distance_m,
        lt.distance_source, lt.final_drift_m, cell(lt.drift_percent, 2),
        m.initialized ? (*m.initialized ? "yes" : "no") : "n/a", cell(m.init_time_s, 2));
    if (!lt.rpe.empty()) {
      out << "| RPE segment [m] | pairs | translation RMSE [m] | rotation RMSE [deg] |\n"
             "|---|---|---|---|\n";
      for (const RpeSegment& r : lt.rpe) {
        out << fmt::format("| {:g} | {} | {:.3f} | {} |\n", r.segment_m, r.pairs, r.trans_rmse_m,
                           cell(r.rot_rmse_deg, 3));
      }
    }
  });
}

void writeMetricsJson(const std::string& path, const Metrics& m, const ReportContext& c) {
  Json j = Json::object();
  j["frame"] = toString(m.frame);
  j["align"] = toString(m.align);
  if (m.init_window) {
    const WindowMetrics& w = *m.init_window;
    Json& iw = j["init_window"];
    iw["t_start"] = w.t_start_s;
    iw["t_end"] = w.t_end_s;
    iw["rmse_translation_m"] = axisJson(w.translation_m);
    iw["rmse_velocity_mps"] = axisJson(w.velocity_mps);
    iw["rmse_euler_deg"] = optionalVecJson(w.euler_deg, "roll", "pitch", "yaw");
    iw["samples"] = w.samples;
  } else {
    j["init_window"] = Json();
  }
  const LongTermMetrics& lt = m.long_term;
  Json& l = j["long_term"];
  l["duration_s"] = lt.duration_s;
  l["distance_m"] = lt.distance_m;
  l["distance_source"] = lt.distance_source;
  l["ate_rmse_m"] = axisJson(lt.ate_m);
  l["max_abs_error_m"] = vecJson(lt.max_abs_error_m, "x", "y", "z");
  l["final_drift_m"] = lt.final_drift_m;
  l["drift_percent_of_distance"] = lt.drift_percent;
  Json& rpe = l["rpe"];
  rpe = Json::array();
  for (const RpeSegment& r : lt.rpe) {
    Json s = Json::object();
    s["segment_m"] = r.segment_m;
    s["trans_rmse_m"] = r.trans_rmse_m;
    s["rot_rmse_deg"] = r.rot_rmse_deg;
    s["pairs"] = r.pairs;
    rpe.push(s);
  }
  l["t_start"] = lt.t_start_s;
  l["t_end"] = lt.t_end_s;
  j["initialized"] = Json(m.initialized);
  j["init_time_s"] = m.init_time_s;
  j["init_method"] = Json(m.init_method);
  j["real_time_factor"] = m.real_time_factor;

  Json& ref = j["reference"];
  ref["positions"] = c.reference;
  ref["attitude_velocity"] = c.attitude_reference.empty() ? Json() : Json(c.attitude_reference);
  ref["rtk_rows"] = Json(c.rtk_rows);
  ref["rtk_rows_skipped_not_fixed"] = Json(c.rtk_rows_not_fixed);
  // How much of the RTK log had a fix, and of the run a reference (rows in gaps have none).
  ref["rtk_fixed_fraction"] = c.rtk_rows && *c.rtk_rows > 0
                                  ? Json(1.0 - static_cast<double>(*c.rtk_rows_not_fixed) /
                                                   static_cast<double>(*c.rtk_rows))
                                  : Json();
  ref["rtk_latency_s"] = Json(c.rtk_latency_s);
  ref["origin"] = optionalVecJson(c.origin_lla, "latitude_deg", "longitude_deg", "altitude_m");
  ref["lever_arm_b_m"] = vecJson(c.p_b_point, "x", "y", "z");
  ref["format"] = c.reference_format;
  ref["time_unit"] = c.reference_time_unit;
  ref["groundtruth_offset_enu_m"] = optionalVecJson(c.groundtruth_offset_m, "x", "y", "z");
  ref["groundtruth_offset_residual_m"] = c.groundtruth_offset_residual_m;
  Json& est = j["estimate"];
  est["file"] = c.estimate;
  est["format"] = c.estimate_format;
  est["time_unit"] = c.estimate_time_unit;
  est["t0_ns"] = c.t0_ns;
  Json& as = j["association"];
  as["max_gap_s"] = c.max_gap_s;
  as["estimate_rows"] = c.estimate_rows;
  as["associated_rows"] = c.associated_rows;
  as["rows_outside_reference"] = c.rows_outside_reference;
  as["rows_in_reference_gaps"] = c.rows_in_gaps;
  as["fraction_with_reference"] =
      c.estimate_rows > 0
          ? Json(static_cast<double>(c.associated_rows) / static_cast<double>(c.estimate_rows))
          : Json();
  Json& al = j["alignment"];
  al["fit_window"] = c.fit_window;
  al["fit_t_start"] = c.fit_t_start_s;
  al["fit_t_end"] = c.fit_t_end_s;
  al["fit_poses"] = c.fit_pairs;
  al["yaw_from"] = c.yaw_from.empty() ? Json() : Json(c.yaw_from);
  al["fit_horizontal_spread_m"] = c.fit_horizontal_spread_m;
  al["scale"] = c.alignment.scale;
  Json& rot = al["rotation_enu_from_estimate"];
  rot = Json::array();
  for (int r = 0; r < 3; ++r) {
    Json row = Json::array();
    for (int k = 0; k < 3; ++k) row.push(c.alignment.R(r, k));
    rot.push(row);
  }
  al["translation_enu_m"] = vecJson(c.alignment.t, "x", "y", "z");
  writeFileAtomically(path, [&](std::ostream& out) { out << j.dump() << '\n'; });
}

namespace {

// metrics.json as read back: every key required, null where the writer writes null.
class MetricsReader {
 public:
  explicit MetricsReader(std::string path) : path_(std::move(path)) {}

  YAML::Node map(const YAML::Node& parent, const std::string& key) const {
    const YAML::Node node = requireKey(parent, key, path_);
    if (!node.IsMap()) throw InputError(path_, yamlLine(node), key, "is not an object");
    return node;
  }
  bool isNull(const YAML::Node& parent, const std::string& key) const {
    return requireKey(parent, key, path_).IsNull();
  }
  double number(const YAML::Node& parent, const std::string& key) const {
    return yamlDouble(requireKey(parent, key, path_), key, path_);
  }
  std::optional<double> optionalNumber(const YAML::Node& parent, const std::string& key) const {
    if (isNull(parent, key)) return std::nullopt;
    return number(parent, key);
  }
  std::string text(const YAML::Node& parent, const std::string& key) const {
    return yamlString(requireKey(parent, key, path_), key, path_);
  }
  Vec3 vec(const YAML::Node& parent, const std::string& key, const char* a, const char* b,
           const char* c) const {
    const YAML::Node v = map(parent, key);
    return Vec3(number(v, a), number(v, b), number(v, c));
  }
  std::optional<AxisRmse> axis(const YAML::Node& parent, const std::string& key) const {
    if (isNull(parent, key)) return std::nullopt;
    const YAML::Node v = map(parent, key);
    return AxisRmse{number(v, "x"), number(v, "y"), number(v, "z"), number(v, "norm")};
  }

 private:
  std::string path_;
};

template <typename Enum>
Enum parseName(const YAML::Node& parent, const std::string& key, const std::string& path,
               const std::vector<Enum>& values) {
  const YAML::Node node = requireKey(parent, key, path);
  const std::string name = yamlString(node, key, path);
  for (const Enum v : values) {
    if (name == toString(v)) return v;
  }
  throw InputError(path, yamlLine(node), key, "unknown value '" + name + "'");
}

}  // namespace

EvalFrame readFrame(const YAML::Node& parent, const std::string& path) {
  return parseName(parent, "frame", path, std::vector<EvalFrame>{EvalFrame::kEnu, EvalFrame::kNed});
}

AlignMethod readAlign(const YAML::Node& parent, const std::string& path) {
  return parseName(parent, "align", path,
                   std::vector<AlignMethod>{AlignMethod::kPosYaw, AlignMethod::kSe3,
                                            AlignMethod::kSim3, AlignMethod::kNone});
}

Metrics readMetricsJson(const std::string& path) {
  const YAML::Node root = loadYamlFile(path);
  if (!root.IsMap()) throw InputError(path, 1, "", "metrics.json is not a JSON object");
  const MetricsReader r(path);
  Metrics m;
  m.frame = readFrame(root, path);
  m.align = readAlign(root, path);
  if (!r.isNull(root, "init_window")) {
    const YAML::Node iw = r.map(root, "init_window");
    WindowMetrics w;
    w.t_start_s = r.number(iw, "t_start");
    w.t_end_s = r.number(iw, "t_end");
    w.translation_m = r.axis(iw, "rmse_translation_m");
    w.velocity_mps = r.axis(iw, "rmse_velocity_mps");
    if (!r.isNull(iw, "rmse_euler_deg"))
      w.euler_deg = r.vec(iw, "rmse_euler_deg", "roll", "pitch", "yaw");
    w.samples = static_cast<size_t>(yamlInt(requireKey(iw, "samples", path), "samples", path));
    m.init_window = w;
  }
  const YAML::Node l = r.map(root, "long_term");
  LongTermMetrics& lt = m.long_term;
  lt.duration_s = r.number(l, "duration_s");
  lt.distance_m = r.number(l, "distance_m");
  lt.distance_source = r.text(l, "distance_source");
  const std::optional<AxisRmse> ate = r.axis(l, "ate_rmse_m");
  if (!ate) throw InputError(path, yamlLine(l["ate_rmse_m"]), "ate_rmse_m", "is null");
  lt.ate_m = *ate;
  lt.max_abs_error_m = r.vec(l, "max_abs_error_m", "x", "y", "z");
  lt.final_drift_m = r.number(l, "final_drift_m");
  lt.drift_percent = r.optionalNumber(l, "drift_percent_of_distance");
  const YAML::Node rpe = requireKey(l, "rpe", path);
  if (!rpe.IsSequence()) throw InputError(path, yamlLine(rpe), "rpe", "is not an array");
  for (const YAML::Node& s : rpe) {
    RpeSegment segment;
    segment.segment_m = r.number(s, "segment_m");
    segment.trans_rmse_m = r.number(s, "trans_rmse_m");
    segment.rot_rmse_deg = r.optionalNumber(s, "rot_rmse_deg");
    segment.pairs = static_cast<size_t>(yamlInt(requireKey(s, "pairs", path), "pairs", path));
    lt.rpe.push_back(segment);
  }
  lt.t_start_s = r.number(l, "t_start");
  lt.t_end_s = r.number(l, "t_end");
  if (!r.isNull(root, "initialized")) {
    m.initialized = yamlBool(requireKey(root, "initialized", path), "initialized", path);
  }
  m.init_time_s = r.optionalNumber(root, "init_time_s");
  if (!r.isNull(root, "init_method")) m.init_method = r.text(root, "init_method");
  m.real_time_factor = r.optionalNumber(root, "real_time_factor");
  return m;
}

}  // namespace hvio::eval
