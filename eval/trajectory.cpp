#include "eval/trajectory.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>

#include <spdlog/spdlog.h>

#include "core/error.h"
#include "core/time.h"
#include "io/csv.h"

namespace hvio::eval {
namespace {

// A median step at or above this many units means the timestamps are nanoseconds.
constexpr double kNsStepThreshold = 1e4;

struct RawRow {
  int line = 0;
  std::string t_text;
  double t_value = 0.0;
  Vec3 p = Vec3::Zero();
  Quat q = Quat::Identity();
  Vec3 v = Vec3::Zero();
};

TrajectoryFormat detectFormat(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "", "cannot open file");
  std::string line;
  while (std::getline(in, line)) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    return line.find(',') != std::string::npos ? TrajectoryFormat::kAslCsv : TrajectoryFormat::kTum;
  }
  throw InputError(path, 0, "", "no trajectory rows (empty file)");
}

Quat unitQuat(const CsvRow& row, double w, double x, double y, double z, const std::string& field) {
  const Quat q(w, x, y, z);
  // A stored unit quaternion rounded to a few digits is within 1e-3 of unit length; far off
  // means the columns are not a quaternion (wrong format or order).
  if (std::abs(q.norm() - 1.0) > 0.01) {
    throw InputError(row.file(), row.line(), field,
                     "quaternion norm " + std::to_string(q.norm()) + " is not 1");
  }
  return q.normalized();
}

RawRow parseRow(const CsvRow& row, TrajectoryFormat format, size_t* width) {
  if (*width == 0) {
    const bool ok = format == TrajectoryFormat::kTum
                        ? row.size() == 8
                        : (row.size() == 8 || row.size() == 11 || row.size() == 17);
    if (!ok) {
      throw InputError(
          row.file(), row.line(), "",
          format == TrajectoryFormat::kTum
              ? "expected 8 TUM columns (t x y z qx qy qz qw), found " + std::to_string(row.size())
              : "expected 8 (t, p xyz, q wxyz), 11 (+ v xyz) or 17 (+ biases) "
                "columns, found " +
                    std::to_string(row.size()));
    }
    *width = row.size();
  }
  if (row.size() != *width) {
    throw InputError(row.file(), row.line(), "",
                     "expected " + std::to_string(*width) + " columns like the first row, found " +
                         std::to_string(row.size()));
  }
  RawRow raw;
  raw.line = row.line();
  raw.t_text = row.text(0);
  raw.t_value = row.number(0, "timestamp");
  raw.p = Vec3(row.number(1, "x"), row.number(2, "y"), row.number(3, "z"));
  if (format == TrajectoryFormat::kTum) {
    raw.q = unitQuat(row, row.number(7, "qw"), row.number(4, "qx"), row.number(5, "qy"),
                     row.number(6, "qz"), "column 5 (qx)");
  } else {
    raw.q = unitQuat(row, row.number(4, "q_w"), row.number(5, "q_x"), row.number(6, "q_y"),
                     row.number(7, "q_z"), "column 5 (q_w)");
    if (*width >= 11)
      raw.v = Vec3(row.number(8, "v_x"), row.number(9, "v_y"), row.number(10, "v_z"));
  }
  return raw;
}

TimeUnit detectUnit(const std::vector<RawRow>& rows) {
  // Repeated times (step 0) say nothing about the unit.
  std::vector<double> steps;
  for (size_t i = 1; i < rows.size(); ++i) {
    const double step = rows[i].t_value - rows[i - 1].t_value;
    if (step > 0.0) steps.push_back(step);
  }
  if (steps.empty()) {
    // A single time: only the magnitude is left; 1e12 s is 30,000 years, 1e12 ns 17 minutes.
    return rows.front().t_value >= 1e12 ? TimeUnit::kNanoseconds : TimeUnit::kSeconds;
  }
  std::nth_element(steps.begin(), steps.begin() + static_cast<long>(steps.size() / 2), steps.end());
  return steps[steps.size() / 2] >= kNsStepThreshold ? TimeUnit::kNanoseconds : TimeUnit::kSeconds;
}

int64_t parseNs(const std::string& text, const std::string& file, int line) {
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (end == text.c_str() + text.size() && errno == 0) return static_cast<int64_t>(v);
  // "1.4036e18": a float spelling of nanoseconds.
  const long double d = std::strtold(text.c_str(), &end);
  if (end != text.c_str() + text.size() || !std::isfinite(static_cast<double>(d)) ||
      std::abs(d) > 9.2e18L) {
    throw InputError(file, line, "column 1 (timestamp)", "'" + text + "' is not a time in ns");
  }
  return static_cast<int64_t>(std::llround(static_cast<double>(d)));
}

}  // namespace

const char* toString(TrajectoryFormat format) {
  return format == TrajectoryFormat::kTum ? "tum" : "asl_csv";
}

const char* toString(TimeUnit unit) { return unit == TimeUnit::kSeconds ? "s" : "ns"; }

int64_t parseSecondsToNs(const std::string& text, const std::string& file, int line,
                         const std::string& field) {
  const std::optional<int64_t> t_ns = hvio::parseSecondsToNs(text);
  if (!t_ns) throw InputError(file, line, field, "'" + text + "' is not a time in s");
  return *t_ns;
}

TrajectoryFile readTrajectoryFile(const std::string& path) {
  TrajectoryFile file;
  file.path = path;
  file.format = detectFormat(path);
  CsvReader reader(path, file.format == TrajectoryFormat::kTum ? ' ' : ',');
  std::vector<RawRow> rows;
  size_t width = 0;
  CsvRow row;
  while (reader.next(&row)) rows.push_back(parseRow(row, file.format, &width));
  if (rows.empty()) throw InputError(path, 0, "", "no trajectory rows (empty file)");
  file.time_unit = detectUnit(rows);

  Trajectory& traj = file.trajectory;
  RepeatedTimes times(path);
  for (const RawRow& raw : rows) {
    const int64_t t_ns = file.time_unit == TimeUnit::kNanoseconds
                             ? parseNs(raw.t_text, path, raw.line)
                             : parseSecondsToNs(raw.t_text, path, raw.line, "column 1 (timestamp)");
    if (!times.keep(raw.line, t_ns)) continue;
    traj.t_ns.push_back(t_ns);
    traj.p_w_b.push_back(raw.p);
    traj.q_w_b.push_back(raw.q);
    if (width >= 11) traj.v_w_b.push_back(raw.v);
  }
  times.warnIfAny();
  spdlog::info("{}: {} rows, {} format, timestamps in {}{}", path, traj.size(),
               file.format == TrajectoryFormat::kTum ? "TUM" : "EuRoC/ASL csv",
               toString(file.time_unit), traj.hasVelocity() ? ", with velocity" : "");
  return file;
}

Lookup findBracket(const std::vector<int64_t>& t_ns, int64_t t, int64_t max_gap_ns,
                   Bracket* bracket) {
  if (t_ns.empty() || t < t_ns.front() || t > t_ns.back()) return Lookup::kOutside;
  const auto it = std::lower_bound(t_ns.begin(), t_ns.end(), t);
  const size_t i1 = static_cast<size_t>(it - t_ns.begin());
  if (*it == t) {
    *bracket = {i1, i1, 0.0};
    return Lookup::kFound;
  }
  const size_t i0 = i1 - 1;
  if (t_ns[i1] - t_ns[i0] > max_gap_ns) return Lookup::kGap;
  *bracket = {i0, i1, static_cast<double>(t - t_ns[i0]) / static_cast<double>(t_ns[i1] - t_ns[i0])};
  return Lookup::kFound;
}

Vec3 interpolate(const std::vector<Vec3>& values, const Bracket& b) {
  return (1.0 - b.alpha) * values[b.i0] + b.alpha * values[b.i1];
}

Quat interpolate(const std::vector<Quat>& values, const Bracket& b) {
  return values[b.i0].slerp(b.alpha, values[b.i1]).normalized();
}

}  // namespace hvio::eval
