// Trajectories as the evaluator sees them, the reader of plain trajectory files (TUM or
// EuRoC/ASL csv, timestamps in s or ns, detected from the file) and time interpolation.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/types.h"

namespace hvio::eval {

// Poses (and velocities when known) of the body b in some world frame w.
struct Trajectory {
  std::vector<int64_t> t_ns;
  std::vector<Vec3> p_w_b;
  std::vector<Quat> q_w_b;
  std::vector<Vec3> v_w_b;  // empty when the source has no velocity (TUM, 8-column csv)

  size_t size() const { return t_ns.size(); }
  bool empty() const { return t_ns.empty(); }
  bool hasVelocity() const { return !v_w_b.empty(); }
};

enum class TrajectoryFormat { kAslCsv, kTum };
enum class TimeUnit { kSeconds, kNanoseconds };
const char* toString(TrajectoryFormat format);
const char* toString(TimeUnit unit);

struct TrajectoryFile {
  std::string path;
  TrajectoryFormat format = TrajectoryFormat::kAslCsv;
  TimeUnit time_unit = TimeUnit::kNanoseconds;
  Trajectory trajectory;
};

// Reads a TUM file ("t x y z qx qy qz qw", blank separated) or an EuRoC/ASL csv ("t, p xyz,
// q wxyz [, v xyz [, b_w xyz, b_a xyz]]"): comma-separated rows mean ASL. The time unit is
// detected from the median step between rows (>= 1e4 means ns: rates below 100 kHz in ns, above
// 1e-4 Hz in s), so seconds and nanoseconds work in both formats. A row repeating the previous
// row's time is dropped (the first is kept) with one warning counting them (io/csv.h
// RepeatedTimes). Throws InputError naming file, line and column on any bad row, decreasing
// time or an empty file.
TrajectoryFile readTrajectoryFile(const std::string& path);

// Exact decimal seconds ("1403636579.763555584") to ns; InputError naming the field if not a
// finite number.
int64_t parseSecondsToNs(const std::string& text, const std::string& file, int line,
                         const std::string& field);

// The samples i0, i1 = i0 + 1 around t with t_ns[i0] <= t <= t_ns[i1] and the fraction alpha of
// the way from i0 to i1 (an exact hit has i1 == i0, alpha 0).
struct Bracket {
  size_t i0 = 0;
  size_t i1 = 0;
  double alpha = 0.0;
};

enum class Lookup { kFound, kOutside, kGap };

// Finds the bracket of t in sorted t_ns. kOutside before the first or after the last sample (no
// extrapolation); kGap when the bracketing samples are more than max_gap_ns apart (a gap in the
// reference is a gap in the errors, not an interpolation across it).
Lookup findBracket(const std::vector<int64_t>& t_ns, int64_t t, int64_t max_gap_ns,
                   Bracket* bracket);

// Linear interpolation of positions or velocities, slerp of attitudes.
Vec3 interpolate(const std::vector<Vec3>& values, const Bracket& b);
Quat interpolate(const std::vector<Quat>& values, const Bracket& b);

}  // namespace hvio::eval
