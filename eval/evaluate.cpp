#include "eval/evaluate.h"

#include <cmath>
#include <filesystem>

#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>
#include <yaml-cpp/yaml.h>

#include "core/error.h"
#include "core/time.h"
#include "eval/html_report.h"
#include "eval/report.h"
#include "eval/run_info.h"
#include "eval/trajectory.h"
#include "io/asl_files.h"
#include "io/asl_reader.h"
#include "io/sensor_yaml.h"
#include "io/staged_directory.h"

namespace hvio::eval {

// Marker kind of an eval folder (io/staged_directory.h): only those are ever replaced.
constexpr const char* kEvalKind = "eval";
namespace fs = std::filesystem;
namespace {

// What the estimate is compared against, in local ENU (E).
struct Reference {
  std::string position_source;  // file the positions come from
  std::vector<int64_t> t_ns;
  std::vector<Vec3> p_E_point;    // RTK antenna, or the body itself
  std::vector<Vec3> std_E_point;  // RTK standard deviation per axis; empty without RTK
  Vec3 p_b_point = Vec3::Zero();
  std::optional<Trajectory> states;  // attitude (+ velocity) reference in E
  std::string states_source;
  std::string states_kind;  // distance_source when the distance runs along `states`
  std::optional<RtkTrack> rtk;
  std::optional<Vec3> groundtruth_offset_m;  // translation ground-truth world -> E
  std::optional<double> groundtruth_offset_residual_m;
  std::string format = "rtk_csv";  // of the position file
  std::string time_unit = "ns";
};

struct Inputs {
  Reference reference;
  TrajectoryFile estimate;
  std::optional<RunInfo> run;
  std::string default_out_dir;
};

// One estimate row with the reference interpolated at its time.
struct Pair {
  int64_t t_ns = 0;
  Vec3 p_w_b;
  Quat q_w_b;
  std::optional<Vec3> v_w_b;
  Vec3 p_E_point;
  double sigma_point_m = 0.0;        // norm of the RTK standard deviation, 0 without RTK
  std::optional<Vec3> p_E_b_states;  // the attitude reference's own (ground-truth) position
  std::optional<Quat> q_E_b_ref;
  std::optional<Vec3> v_E_ref;
};

struct Association {
  std::vector<Pair> pairs;
  size_t outside = 0;  // estimate rows before or after the reference
  size_t gap = 0;      // estimate rows inside a reference gap
};

struct Fit {
  Sim3 T_E_w;
  std::string window_source;  // "init_window", "first_<N>s" or "whole_run"
  int64_t t_start_ns = 0;
  int64_t t_end_ns = 0;
  size_t pairs = 0;
  std::string yaw_from;  // posyaw: "positions" or "reference_attitude"
  double horizontal_spread_m = 0.0;
};

int64_t maxGapNs(const EvalParams& params) { return secondsToNs(params.max_gap_s); }

// Ground truth is taken as ENU (the simulator's world), so it differs from E by a translation:
// the mean offset between the RTK antenna and the antenna the ground truth predicts. With RTK
// only the ground truth's attitude and velocity are used, which the translation does not touch;
// the fit's residual checks the assumption (a rotated or scaled ground truth leaves metres).
void attachGroundTruth(Reference* ref, Trajectory gt, const std::string& gt_path,
                       int64_t max_gap_ns) {
  if (ref->rtk) {
    Vec3 sum = Vec3::Zero();
    std::vector<Vec3> offsets;
    for (size_t i = 0; i < ref->t_ns.size(); ++i) {
      Bracket b;
      if (findBracket(gt.t_ns, ref->t_ns[i], max_gap_ns, &b) != Lookup::kFound) continue;
      const Vec3 p_g_a = interpolate(gt.p_w_b, b) + interpolate(gt.q_w_b, b) * ref->p_b_point;
      offsets.push_back(ref->p_E_point[i] - p_g_a);
      sum += offsets.back();
    }
    if (offsets.empty()) {
      throw InputError(gt_path, 0, "timestamp", "no time overlap with rtk0/data.csv");
    }
    const Vec3 offset = sum / static_cast<double>(offsets.size());
    double sq = 0.0;
    for (const Vec3& o : offsets) sq += (o - offset).squaredNorm();
    ref->groundtruth_offset_m = offset;
    const double residual_m = std::sqrt(sq / static_cast<double>(offsets.size()));
    ref->groundtruth_offset_residual_m = residual_m;
    // More than RTK noise left over means the ground truth is not ENU at the RTK origin.
    if (residual_m > 0.1) {
      spdlog::warn("{}: ground truth and RTK disagree by {:.3f} m RMS after a translation", gt_path,
                   residual_m);
    }
    for (Vec3& p : gt.p_w_b) p += offset;
  }
  ref->states = std::move(gt);
  ref->states_source = gt_path;
  ref->states_kind = "groundtruth";
}

Inputs loadDatasetInputs(const EvalOptions& options) {
  Inputs in;
  const AslLayout layout(options.dataset_dir);
  const std::string rtk_csv = layout.rtk() + "/data.csv";
  const std::string gt_csv = layout.groundTruth() + "/data.csv";
  const bool has_rtk = fs::exists(rtk_csv);
  const bool has_gt = fs::exists(gt_csv);
  if (!has_rtk && !has_gt) {
    throw InputError(
        layout.mav0, 0, "rtk0",
        "no reference: neither rtk0/data.csv nor state_groundtruth_estimate0/data.csv");
  }
  Reference& ref = in.reference;
  if (has_rtk) {
    const RtkCalibration rtk = readRtkSensorYaml(layout.rtk() + "/sensor.yaml");
    ref.rtk = rtkTrack(readRtkCsv(rtk_csv), rtk_csv);
    // A row is written latency_s after the time its position holds.
    ref.rtk->latency_s = rtk.latency_s;
    for (int64_t& t_ns : ref.rtk->t_ns) t_ns -= secondsToNs(rtk.latency_s);
    ref.position_source = rtk_csv;
    ref.t_ns = ref.rtk->t_ns;
    ref.p_E_point = ref.rtk->p_enu_antenna;
    ref.std_E_point = ref.rtk->std_enu_m;
    ref.p_b_point = rtk.p_b_antenna;
  }
  if (has_gt) {
    TrajectoryFile file = readTrajectoryFile(gt_csv);
    Trajectory& gt = file.trajectory;
    if (!has_rtk) {
      ref.format = toString(file.format);
      ref.time_unit = toString(file.time_unit);
      ref.position_source = gt_csv;
      ref.t_ns = gt.t_ns;
      ref.p_E_point = gt.p_w_b;
    }
    attachGroundTruth(&ref, std::move(gt), gt_csv, maxGapNs(options.params));
  }

  std::error_code error;  // a name the file system refuses is no folder either
  if (!fs::is_directory(options.run_dir, error)) {
    throw InputError(options.run_dir, 0, "--run", "run folder does not exist");
  }
  const fs::path run(options.run_dir);
  const fs::path csv = run / "trajectory.csv";
  const fs::path tum = run / "trajectory.tum";
  if (!fs::exists(csv) && !fs::exists(tum)) {
    throw InputError(options.run_dir, 0, "trajectory.csv", "missing (nor trajectory.tum)");
  }
  in.estimate = readTrajectoryFile(fs::exists(csv) ? csv.string() : tum.string());
  if (fs::exists(run / "run.json")) in.run = readRunJson((run / "run.json").string());
  in.default_out_dir = (run / "eval").string();
  return in;
}

Inputs loadFileInputs(const EvalOptions& options) {
  Inputs in;
  TrajectoryFile file = readTrajectoryFile(options.reference_file);
  Trajectory& gt = file.trajectory;
  Reference& ref = in.reference;
  ref.format = toString(file.format);
  ref.time_unit = toString(file.time_unit);
  ref.position_source = options.reference_file;
  ref.t_ns = gt.t_ns;
  ref.p_E_point = gt.p_w_b;
  ref.states = std::move(gt);
  ref.states_source = options.reference_file;
  ref.states_kind = "reference_file";
  in.estimate = readTrajectoryFile(options.estimate_file);
  in.default_out_dir = (fs::path(options.estimate_file).parent_path() / "eval").string();
  return in;
}

Association associate(const Reference& ref, const Trajectory& est, int64_t max_gap_ns) {
  Association a;
  for (size_t k = 0; k < est.size(); ++k) {
    Bracket b;
    const Lookup lookup = findBracket(ref.t_ns, est.t_ns[k], max_gap_ns, &b);
    if (lookup != Lookup::kFound) {
      ++(lookup == Lookup::kGap ? a.gap : a.outside);
      continue;
    }
    Pair p;
    p.t_ns = est.t_ns[k];
    p.p_w_b = est.p_w_b[k];
    p.q_w_b = est.q_w_b[k];
    if (est.hasVelocity()) p.v_w_b = est.v_w_b[k];
    p.p_E_point = interpolate(ref.p_E_point, b);
    if (!ref.std_E_point.empty()) p.sigma_point_m = interpolate(ref.std_E_point, b).norm();
    Bracket s;
    if (ref.states && findBracket(ref.states->t_ns, p.t_ns, max_gap_ns, &s) == Lookup::kFound) {
      p.p_E_b_states = interpolate(ref.states->p_w_b, s);
      p.q_E_b_ref = interpolate(ref.states->q_w_b, s);
      if (ref.states->hasVelocity()) p.v_E_ref = interpolate(ref.states->v_w_b, s);
    }
    a.pairs.push_back(p);
  }
  return a;
}

std::optional<std::pair<int64_t, int64_t>> initWindowNs(const EvalOptions& options,
                                                        const std::optional<RunInfo>& run,
                                                        int64_t t0_ns) {
  if (options.init_window) {
    return std::make_pair(t0_ns + secondsToNs(options.init_window->t_start_s),
                          t0_ns + secondsToNs(options.init_window->t_end_s));
  }
  if (run && run->init_success.value_or(false) && run->window_t_start_ns && run->window_t_end_ns) {
    if (*run->window_t_end_ns < *run->window_t_start_ns) {
      throw InputError(run->path, 0, "init.window_t_end_ns", "is before init.window_t_start_ns");
    }
    return std::make_pair(*run->window_t_start_ns, *run->window_t_end_ns);
  }
  return std::nullopt;
}

double yawOf(const Mat3& R) { return std::atan2(R(1, 0), R(0, 0)); }

Fit fitAlignment(const EvalOptions& options, const Reference& ref, const Association& a,
                 const std::optional<std::pair<int64_t, int64_t>>& window,
                 const std::string& window_source, const std::string& estimate_path,
                 int64_t t0_ns) {
  Fit fit;
  fit.window_source = "whole_run";
  fit.t_start_ns = a.pairs.front().t_ns;
  fit.t_end_ns = a.pairs.back().t_ns;
  if (options.align == AlignMethod::kPosYaw) {
    if (window) {
      fit.window_source = "init_window";
      std::tie(fit.t_start_ns, fit.t_end_ns) = *window;
    } else {
      fit.window_source = fmt::format("first_{:g}s", options.params.posyaw_fallback_window_s);
      fit.t_end_ns = fit.t_start_ns + secondsToNs(options.params.posyaw_fallback_window_s);
      spdlog::info("no init window: posyaw fitted on the first {:g} s",
                   options.params.posyaw_fallback_window_s);
    }
  }
  std::vector<Vec3> src;
  std::vector<Vec3> dst;
  std::vector<const Pair*> used;
  for (const Pair& p : a.pairs) {
    if (p.t_ns < fit.t_start_ns || p.t_ns > fit.t_end_ns) continue;
    src.push_back(p.p_w_b + p.q_w_b * ref.p_b_point);
    dst.push_back(p.p_E_point);
    used.push_back(&p);
  }
  fit.pairs = src.size();
  if (options.align == AlignMethod::kPosYaw && window && src.empty()) {
    throw InputError(window_source, 0, "init window",
                     fmt::format("no associated estimate rows in it (they span {:.3f}..{:.3f} s "
                                 "from the start)",
                                 nsToSeconds(a.pairs.front().t_ns - t0_ns),
                                 nsToSeconds(a.pairs.back().t_ns - t0_ns)));
  }
  const size_t needed = options.align == AlignMethod::kPosYaw ? 1 : 3;
  if (options.align != AlignMethod::kNone && src.size() < needed) {
    throw InputError(estimate_path, 0, "--align",
                     fmt::format("{} needs at least {} associated poses in its fit window ({}), "
                                 "found {}",
                                 toString(options.align), needed, fit.window_source, src.size()));
  }
  switch (options.align) {
    case AlignMethod::kNone:
      break;
    case AlignMethod::kSe3:
    case AlignMethod::kSim3:
      fit.T_E_w = umeyama(src, dst, options.align == AlignMethod::kSim3);
      break;
    case AlignMethod::kPosYaw: {
      fit.horizontal_spread_m = horizontalSpread(dst);
      const bool have_attitude = std::all_of(
          used.begin(), used.end(), [](const Pair* p) { return p->q_E_b_ref.has_value(); });
      if (fit.horizontal_spread_m < options.params.posyaw_min_spread_m && have_attitude) {
        // Circular mean of the heading offsets between reference and estimated attitudes.
        double s = 0.0;
        double c = 0.0;
        for (const Pair* p : used) {
          const double yaw = yawOf((*p->q_E_b_ref * p->q_w_b.conjugate()).toRotationMatrix());
          s += std::sin(yaw);
          c += std::cos(yaw);
        }
        fit.T_E_w = fitTranslationForYaw(src, dst, std::atan2(s, c));
        fit.yaw_from = "reference_attitude";
      } else {
        if (fit.horizontal_spread_m < options.params.posyaw_min_spread_m) {
          spdlog::warn(
              "posyaw: the fit window moves only {:.3f} m horizontally; its yaw is "
              "poorly determined",
              fit.horizontal_spread_m);
        }
        fit.T_E_w = fitPosYaw(src, dst);
        fit.yaw_from = "positions";
      }
      break;
    }
  }
  return fit;
}

std::vector<ErrorRow> errorRows(const Association& a, const Reference& ref, const Sim3& T_E_w,
                                EvalFrame frame, int64_t t0_ns,
                                const std::optional<std::pair<int64_t, int64_t>>& window) {
  const Mat3 C_F_E = frameFromEnu(frame);
  const Mat3 C_N_E = nedFromEnu();
  std::vector<ErrorRow> rows;
  rows.reserve(a.pairs.size());
  for (const Pair& p : a.pairs) {
    const Mat3 R_E_b_est = T_E_w.R * p.q_w_b.toRotationMatrix();
    const Vec3 p_E_b_est = T_E_w * p.p_w_b;
    const Vec3 p_E_b_ref = p.p_E_point - R_E_b_est * ref.p_b_point;
    ErrorRow row;
    row.t_ns = p.t_ns;
    row.t_s = nsToSeconds(p.t_ns - t0_ns);
    row.in_init_window = window && p.t_ns >= window->first && p.t_ns <= window->second;
    row.p_ref = C_F_E * p_E_b_ref;
    row.p_est = C_F_E * p_E_b_est;
    row.e_p = row.p_est - row.p_ref;
    row.R_ref = C_F_E * (p.q_E_b_ref ? p.q_E_b_ref->toRotationMatrix() : R_E_b_est);
    row.R_est = C_F_E * R_E_b_est;
    if (p.q_E_b_ref) {
      row.e_euler_deg = eulerErrorDeg(C_N_E * R_E_b_est, C_N_E * p.q_E_b_ref->toRotationMatrix());
    }
    if (p.v_w_b && p.v_E_ref) {
      row.e_v = C_F_E * (T_E_w.scale * (T_E_w.R * *p.v_w_b) - *p.v_E_ref);
    }
    rows.push_back(row);
  }
  return rows;
}

template <typename Get>
std::optional<AxisRmse> rmseOf(const std::vector<const ErrorRow*>& rows, Get get) {
  std::vector<Vec3> values;
  for (const ErrorRow* r : rows) {
    if (const std::optional<Vec3> v = get(*r)) values.push_back(*v);
  }
  if (values.empty()) return std::nullopt;
  return rmse(values);
}

WindowMetrics windowMetrics(const std::vector<ErrorRow>& rows, int64_t t_start_ns, int64_t t_end_ns,
                            int64_t t0_ns) {
  WindowMetrics m;
  m.t_start_s = nsToSeconds(t_start_ns - t0_ns);
  m.t_end_s = nsToSeconds(t_end_ns - t0_ns);
  std::vector<const ErrorRow*> in;
  for (const ErrorRow& r : rows) {
    if (r.in_init_window) in.push_back(&r);
  }
  m.samples = in.size();
  if (in.empty()) {
    spdlog::warn("the init window [{:.3f}, {:.3f}] s has no associated estimate rows", m.t_start_s,
                 m.t_end_s);
    return m;
  }
  m.translation_m = rmseOf(in, [](const ErrorRow& r) { return std::optional<Vec3>(r.e_p); });
  m.velocity_mps = rmseOf(in, [](const ErrorRow& r) { return r.e_v; });
  if (const auto euler = rmseOf(in, [](const ErrorRow& r) { return r.e_euler_deg; })) {
    m.euler_deg = Vec3(euler->x, euler->y, euler->z);
  }
  return m;
}

struct DistanceTrack {
  std::string source;
  std::vector<double> along_m;  // one per pair
};

// The reference positions are RTK (noisy at 10 Hz: at rest its polyline grows without bound)
// wherever there is RTK, so distance runs along the ground truth when it covers every pair and
// along the RTK track with its noise kept out otherwise.
DistanceTrack distanceTrack(const Reference& ref, const std::vector<const Pair*>& pairs,
                            const std::vector<Vec3>& p_ref, const EvalParams& params) {
  DistanceTrack track;
  std::vector<Vec3> truth;
  for (const Pair* p : pairs) {
    if (p->p_E_b_states) truth.push_back(*p->p_E_b_states);
  }
  if (truth.size() == pairs.size()) {
    track.source = ref.states_kind;
    track.along_m = distanceAlong(truth);
    return track;
  }
  if (ref.states) {
    spdlog::info("{} does not cover every estimate row: distance along the RTK track",
                 ref.states_source);
  }
  std::vector<double> sigma_m;
  for (const Pair* p : pairs) sigma_m.push_back(std::max(p->sigma_point_m, params.rtk_min_sigma_m));
  track.source = "rtk_noise_suppressed";
  track.along_m = distanceAlongNoisy(p_ref, sigma_m, params.distance_noise_k);
  return track;
}

LongTermMetrics longTermMetrics(const std::vector<ErrorRow>& rows, const Association& a,
                                const Reference& reference, int64_t t_start_ns,
                                const EvalParams& params, const std::string& window_source) {
  std::vector<Vec3> errors;
  PoseSeries ref;
  PoseSeries est;
  std::vector<const Pair*> pairs;
  bool has_ref_attitude = true;
  const ErrorRow* first = nullptr;
  const ErrorRow* last = nullptr;
  for (size_t k = 0; k < rows.size(); ++k) {
    const ErrorRow& r = rows[k];
    if (r.t_ns < t_start_ns) continue;
    if (!first) first = &r;
    pairs.push_back(&a.pairs[k]);
    last = &r;
    errors.push_back(r.e_p);
    ref.p.push_back(r.p_ref);
    ref.R.push_back(r.R_ref);
    est.p.push_back(r.p_est);
    est.R.push_back(r.R_est);
    has_ref_attitude = has_ref_attitude && r.e_euler_deg.has_value();
  }
  if (!first) {
    throw InputError(window_source, 0, "init window",
                     "starts after the last associated estimate row");
  }
  LongTermMetrics m;
  m.t_start_s = first->t_s;
  m.t_end_s = last->t_s;
  m.duration_s = nsToSeconds(last->t_ns - first->t_ns);
  const DistanceTrack track = distanceTrack(reference, pairs, ref.p, params);
  m.distance_source = track.source;
  m.distance_m = track.along_m.back();
  m.ate_m = rmse(errors);
  m.max_abs_error_m = maxAbs(errors);
  m.final_drift_m = errors.back().norm();
  // Less than a centimetre of travel: a percentage of it means nothing.
  if (m.distance_m > 0.01) m.drift_percent = 100.0 * m.final_drift_m / m.distance_m;
  const std::vector<double> segments =
      params.rpe_segments_m.empty() ? defaultRpeSegments(m.distance_m) : params.rpe_segments_m;
  m.rpe = relativePoseError(ref, est, track.along_m, has_ref_attitude, segments);
  return m;
}

void addRunInfo(Metrics* m, const std::optional<RunInfo>& run, int64_t t0_ns) {
  if (!run) return;
  m->initialized = run->init_success;
  m->init_method = run->init_method;
  m->real_time_factor = run->real_time_factor;
  if (run->init_success.value_or(false) && run->init_t_ns) {
    m->init_time_s = nsToSeconds(*run->init_t_ns - t0_ns);
  }
}

ReportContext reportContext(const EvalOptions& options, const Inputs& in, const Association& a,
                            const Fit& fit, int64_t t0_ns) {
  ReportContext context;
  context.reference = in.reference.position_source;
  context.attitude_reference = in.reference.states_source;
  context.estimate = in.estimate.path;
  context.estimate_format = toString(in.estimate.format);
  context.estimate_time_unit = toString(in.estimate.time_unit);
  context.t0_ns = t0_ns;
  context.max_gap_s = options.params.max_gap_s;
  context.estimate_rows = in.estimate.trajectory.size();
  context.associated_rows = a.pairs.size();
  context.rows_outside_reference = a.outside;
  context.rows_in_gaps = a.gap;
  if (in.reference.rtk) {
    context.rtk_rows = in.reference.rtk->rows_total;
    context.rtk_rows_not_fixed = in.reference.rtk->rows_not_fixed;
    context.rtk_latency_s = in.reference.rtk->latency_s;
    context.origin_lla =
        Vec3(in.reference.rtk->origin_latitude_deg, in.reference.rtk->origin_longitude_deg,
             in.reference.rtk->origin_altitude_m);
  }
  context.p_b_point = in.reference.p_b_point;
  context.groundtruth_offset_m = in.reference.groundtruth_offset_m;
  context.groundtruth_offset_residual_m = in.reference.groundtruth_offset_residual_m;
  context.reference_format = in.reference.format;
  context.reference_time_unit = in.reference.time_unit;
  context.alignment = fit.T_E_w;
  context.fit_window = fit.window_source;
  context.fit_t_start_s = nsToSeconds(fit.t_start_ns - t0_ns);
  context.fit_t_end_s = nsToSeconds(fit.t_end_ns - t0_ns);
  context.fit_pairs = fit.pairs;
  context.yaw_from = fit.yaw_from;
  if (options.align == AlignMethod::kPosYaw) {
    context.fit_horizontal_spread_m = fit.horizontal_spread_m;
  }
  return context;
}

}  // namespace

TimeWindow parseTimeWindow(const std::string& text, const std::string& field) {
  const auto colon = text.find(':');
  const auto bad = [&](const std::string& why) {
    return InputError(field, 0, field, "'" + text + "': " + why);
  };
  if (colon == std::string::npos) throw bad("expected T0:T1 in seconds from the start");
  TimeWindow w;
  try {
    size_t used0 = 0;
    size_t used1 = 0;
    const std::string a = text.substr(0, colon);
    const std::string b = text.substr(colon + 1);
    w.t_start_s = std::stod(a, &used0);
    w.t_end_s = std::stod(b, &used1);
    if (used0 != a.size() || used1 != b.size()) throw std::invalid_argument("trailing text");
  } catch (const std::logic_error&) {
    throw bad("T0 and T1 must be numbers (seconds from the start)");
  }
  if (!std::isfinite(w.t_start_s) || !std::isfinite(w.t_end_s) || w.t_start_s < 0.0 ||
      w.t_end_s <= w.t_start_s) {
    throw bad("need 0 <= T0 < T1");
  }
  return w;
}

EvalResult evaluateRun(const EvalOptions& options) {
  if (options.plots) checkPlotFormats(options.plot.formats);
  const bool file_mode = !options.reference_file.empty() || !options.estimate_file.empty();
  if (file_mode && (options.reference_file.empty() || options.estimate_file.empty())) {
    throw InputError(options.reference_file.empty() ? "--reference" : "--estimate", 0, "",
                     "--reference and --estimate go together");
  }
  if (!file_mode && (options.dataset_dir.empty() || options.run_dir.empty())) {
    throw InputError(options.dataset_dir.empty() ? "--dataset" : "--run", 0, "",
                     "give --dataset and --run, or --reference and --estimate");
  }
  const Inputs in = file_mode ? loadFileInputs(options) : loadDatasetInputs(options);
  EvalResult result;
  result.out_dir = options.out_dir.empty() ? in.default_out_dir : options.out_dir;
  // Before any work: a folder that is not ours is refused, not found out at the end.
  StagedDirectory::checkReplaceable(result.out_dir, kEvalKind, "--out");
  const Trajectory& est = in.estimate.trajectory;
  const int64_t t0_ns = est.t_ns.front();
  const int64_t max_gap_ns = maxGapNs(options.params);

  const Association a = associate(in.reference, est, max_gap_ns);
  if (a.pairs.empty()) {
    throw InputError(
        in.estimate.path, 0, "timestamp",
        fmt::format("no time overlap with the reference {} (estimate {:.3f}..{:.3f} "
                    "s, reference {:.3f}..{:.3f} s, absolute; {} rows in gaps)",
                    in.reference.position_source, nsToSeconds(est.t_ns.front()),
                    nsToSeconds(est.t_ns.back()), nsToSeconds(in.reference.t_ns.front()),
                    nsToSeconds(in.reference.t_ns.back()), a.gap));
  }
  if (a.gap + a.outside > 0) {
    spdlog::info(
        "{} of {} estimate rows have no reference ({} outside its time span, {} in gaps "
        "longer than {:g} s)",
        a.gap + a.outside, est.size(), a.outside, a.gap, options.params.max_gap_s);
  }
  const auto window = initWindowNs(options, in.run, t0_ns);
  const std::string window_source =
      options.init_window ? "--init-window" : (in.run ? in.run->path : in.estimate.path);
  const Fit fit =
      fitAlignment(options, in.reference, a, window, window_source, in.estimate.path, t0_ns);
  const std::vector<ErrorRow> rows =
      errorRows(a, in.reference, fit.T_E_w, options.frame, t0_ns, window);

  Metrics& m = result.metrics;
  m.frame = options.frame;
  m.align = options.align;
  if (window) m.init_window = windowMetrics(rows, window->first, window->second, t0_ns);
  m.long_term = longTermMetrics(rows, a, in.reference, window ? window->first : t0_ns,
                                options.params, window_source);
  addRunInfo(&m, in.run, t0_ns);

  const ReportContext context = reportContext(options, in, a, fit, t0_ns);
  const fs::path out(result.out_dir);
  result.errors_csv = (out / "errors.csv").string();
  result.table_md = (out / "table.md").string();
  result.metrics_json = (out / "metrics.json").string();
  StagedDirectory staged(result.out_dir, kEvalKind, "--out");
  const fs::path tmp(staged.path());
  writeErrorsCsv((tmp / "errors.csv").string(), rows);
  writeTableMd((tmp / "table.md").string(), m, context);
  writeMetricsJson((tmp / "metrics.json").string(), m, context);
  if (options.plots) {
    result.plots =
        plotEvaluation(options.plot, staged.path(), in.run ? in.run->path : std::string());
  }
  if (options.report) {
    writeEvalReport(staged.path(), options.command_line, in.run ? in.run->path : std::string());
    result.report_html = (out / "report.html").string();
  }
  staged.commit();
  for (std::string& file : result.plots.files) file = (out / fs::path(file).filename()).string();
  spdlog::info("wrote {}, {}, {}", result.metrics_json, result.errors_csv, result.table_md);
  return result;
}

}  // namespace hvio::eval
