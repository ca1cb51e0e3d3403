#include "io/asl_files.h"

#include <cmath>
#include <iomanip>

#include "core/error.h"
#include "core/time.h"
#include "io/atomic_file.h"

namespace hvio {
namespace {

// Files print quaternions with 6-9 decimals; anything further from unit norm is not a rotation.
constexpr double kUnitQuaternionTolerance = 0.01;

const std::vector<std::string> kStateColumns = {
    "timestamp", "p_x", "p_y",   "p_z",   "q_w",   "q_x",   "q_y",   "q_z",  "v_x",
    "v_y",       "v_z", "b_w_x", "b_w_y", "b_w_z", "b_a_x", "b_a_y", "b_a_z"};

Vec3 vec3At(const CsvRow& row, size_t col, const std::vector<std::string>& names) {
  return Vec3(row.number(col, names[col]), row.number(col + 1, names[col + 1]),
              row.number(col + 2, names[col + 2]));
}

Quat quatFromWxyz(const CsvRow& row, size_t col, const std::vector<std::string>& names) {
  Quat q(row.number(col, names[col]), row.number(col + 1, names[col + 1]),
         row.number(col + 2, names[col + 2]), row.number(col + 3, names[col + 3]));
  if (std::abs(q.norm() - 1.0) > kUnitQuaternionTolerance) {
    throw InputError(row.file(), row.line(), names[col], "quaternion is not unit length");
  }
  return q.normalized();
}

void checkSameWidth(const CsvRow& row, size_t expected) {
  if (row.size() != expected) {
    throw InputError(row.file(), row.line(), "",
                     "expected " + std::to_string(expected) +
                         " columns like the first row, found " + std::to_string(row.size()));
  }
}

}  // namespace

StateTrajectory readStateCsv(const std::string& path) {
  StateTrajectory traj;
  size_t width = 0;
  CsvReader reader(path);
  CsvRow row;
  RepeatedTimes times(path);
  while (reader.next(&row)) {
    if (width == 0) {
      if (row.size() != 8 && row.size() != 11 && row.size() != 17) {
        throw InputError(path, row.line(), "",
                         "expected 8 (t, p, q), 11 (+ v) or 17 (+ biases) columns, found " +
                             std::to_string(row.size()));
      }
      width = row.size();
      traj.has_velocity = width >= 11;
    }
    checkSameWidth(row, width);
    NavState s;
    s.t_ns = row.integer(0, kStateColumns[0]);
    s.p_w_b = vec3At(row, 1, kStateColumns);
    s.q_w_b = quatFromWxyz(row, 4, kStateColumns);
    if (width >= 11) s.v_w_b = vec3At(row, 8, kStateColumns);
    if (width >= 17) {
      s.bias_gyro_radps = vec3At(row, 11, kStateColumns);
      s.bias_accel_mps2 = vec3At(row, 14, kStateColumns);
    }
    if (times.keep(row.line(), s.t_ns)) traj.states.push_back(s);
  }
  times.warnIfAny();
  return traj;
}

void writeStateCsv(const std::string& path, const std::vector<NavState>& states) {
  writeFileAtomically(path, [&](std::ostream& out) {
    out << "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y [],"
           "q_RS_z [],v_RS_R_x [m s^-1],v_RS_R_y [m s^-1],v_RS_R_z [m s^-1],b_w_RS_S_x [rad s^-1],"
           "b_w_RS_S_y [rad s^-1],b_w_RS_S_z [rad s^-1],b_a_RS_S_x [m s^-2],b_a_RS_S_y [m s^-2],"
           "b_a_RS_S_z [m s^-2]\n";
    out << std::setprecision(9);
    for (const NavState& s : states) {
      const Quat& q = s.q_w_b;
      out << s.t_ns << ',' << s.p_w_b.x() << ',' << s.p_w_b.y() << ',' << s.p_w_b.z() << ','
          << q.w() << ',' << q.x() << ',' << q.y() << ',' << q.z() << ',' << s.v_w_b.x() << ','
          << s.v_w_b.y() << ',' << s.v_w_b.z() << ',' << s.bias_gyro_radps.x() << ','
          << s.bias_gyro_radps.y() << ',' << s.bias_gyro_radps.z() << ',' << s.bias_accel_mps2.x()
          << ',' << s.bias_accel_mps2.y() << ',' << s.bias_accel_mps2.z() << '\n';
    }
  });
}

StateTrajectory readTum(const std::string& path) {
  static const std::vector<std::string> kTumColumns = {"t", "x", "y", "z", "qx", "qy", "qz", "qw"};
  StateTrajectory traj;
  CsvReader reader(path, ' ');
  CsvRow row;
  RepeatedTimes times(path);
  while (reader.next(&row)) {
    row.expectColumns(kTumColumns);
    NavState s;
    const std::optional<int64_t> t_ns = parseSecondsToNs(row.text(0));
    if (!t_ns) {
      throw InputError(path, row.line(), "column 1 (t)",
                       "'" + row.text(0) + "' is not a time in s");
    }
    s.t_ns = *t_ns;
    s.p_w_b = vec3At(row, 1, kTumColumns);
    const Quat q(row.number(7, "qw"), row.number(4, "qx"), row.number(5, "qy"),
                 row.number(6, "qz"));
    if (std::abs(q.norm() - 1.0) > kUnitQuaternionTolerance) {
      throw InputError(path, row.line(), "qx", "quaternion is not unit length");
    }
    s.q_w_b = q.normalized();
    if (times.keep(row.line(), s.t_ns)) traj.states.push_back(s);
  }
  times.warnIfAny();
  return traj;
}

void writeTum(const std::string& path, const std::vector<NavState>& states) {
  writeFileAtomically(path, [&](std::ostream& out) {
    out << "# timestamp[s] tx ty tz qx qy qz qw\n";
    for (const NavState& s : states) {
      const Quat& q = s.q_w_b;
      // Seconds from the integer nanoseconds, so all 9 decimals are exact (a double is not).
      const int64_t whole_s = s.t_ns / kNsPerSecond;
      const int64_t frac_ns = s.t_ns % kNsPerSecond;
      out << (s.t_ns < 0 && whole_s == 0 ? "-" : "") << whole_s << '.' << std::setw(9)
          << std::setfill('0') << std::abs(frac_ns) << std::setfill(' ') << std::fixed
          << std::setprecision(9) << ' ' << s.p_w_b.x() << ' ' << s.p_w_b.y() << ' ' << s.p_w_b.z()
          << ' ' << q.x() << ' ' << q.y() << ' ' << q.z() << ' ' << q.w() << '\n';
    }
  });
}

std::vector<RtkSample> readRtkCsv(const std::string& path) {
  static const std::vector<std::string> kColumns = {
      "timestamp", "latitude", "longitude", "altitude", "fix", "std_east", "std_north", "std_up"};
  std::vector<RtkSample> samples;
  CsvReader reader(path);
  CsvRow row;
  RepeatedTimes times(path);
  while (reader.next(&row)) {
    row.expectColumns(kColumns);
    RtkSample s;
    s.t_ns = row.integer(0, kColumns[0]);
    s.latitude_deg = row.number(1, kColumns[1]);
    s.longitude_deg = row.number(2, kColumns[2]);
    s.altitude_m = row.number(3, kColumns[3]);
    if (s.latitude_deg < -90.0 || s.latitude_deg > 90.0) {
      throw InputError(path, row.line(), "column 2 (latitude)", "must be within [-90, 90] deg");
    }
    s.fix = static_cast<int>(row.integer(4, kColumns[4]));
    s.std_enu_m = vec3At(row, 5, kColumns);
    if (times.keep(row.line(), s.t_ns)) samples.push_back(s);
  }
  times.warnIfAny();
  return samples;
}

void writeRtkCsv(const std::string& path, const std::vector<RtkSample>& samples) {
  writeFileAtomically(path, [&](std::ostream& out) {
    out << "#timestamp [ns],latitude [deg],longitude [deg],altitude [m],fix,std_east [m],"
           "std_north [m],std_up [m]\n";
    for (const RtkSample& s : samples) {
      // 1e-10 deg is 0.01 mm on the ground; 0.1 mm in altitude, whatever the altitude.
      out << s.t_ns << ',' << std::fixed << std::setprecision(10) << s.latitude_deg << ','
          << s.longitude_deg << ',' << std::setprecision(4) << s.altitude_m << ',' << s.fix << ','
          << s.std_enu_m.x() << ',' << s.std_enu_m.y() << ',' << s.std_enu_m.z() << '\n';
    }
  });
}

ImuSample parseImuRow(const CsvRow& row) {
  static const std::vector<std::string> kColumns = {"timestamp", "w_RS_S_x", "w_RS_S_y", "w_RS_S_z",
                                                    "a_RS_S_x",  "a_RS_S_y", "a_RS_S_z"};
  row.expectColumns(kColumns);
  ImuSample s;
  s.t_ns = row.integer(0, kColumns[0]);
  s.w_b_radps = vec3At(row, 1, kColumns);
  s.a_b_mps2 = vec3At(row, 4, kColumns);
  return s;
}

void writeImuCsv(const std::string& path, const std::vector<ImuSample>& samples) {
  writeFileAtomically(path, [&](std::ostream& out) {
    out << "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
           "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n";
    out << std::setprecision(10);
    for (const ImuSample& s : samples) {
      out << s.t_ns << ',' << s.w_b_radps.x() << ',' << s.w_b_radps.y() << ',' << s.w_b_radps.z()
          << ',' << s.a_b_mps2.x() << ',' << s.a_b_mps2.y() << ',' << s.a_b_mps2.z() << '\n';
    }
  });
}

}  // namespace hvio
