// The per-sensor CSV files of an ASL folder (DESIGN §4, §6) and the TUM trajectory format. The
// state, TUM and RTK readers keep the first of rows with a repeated time and reject decreasing
// times (io/csv.h RepeatedTimes).
#pragma once

#include <string>
#include <vector>

#include "core/measurements.h"
#include "io/csv.h"

namespace hvio {

// A trajectory of states. EuRoC estimate files always have poses; velocity and biases only
// when the file has those columns (has_velocity), TUM files never do.
struct StateTrajectory {
  std::vector<NavState> states;
  bool has_velocity = false;
};

// EuRoC state columns: t_ns, p xyz, q wxyz [, v xyz, b_w xyz, b_a xyz].
StateTrajectory readStateCsv(const std::string& path);
void writeStateCsv(const std::string& path, const std::vector<NavState>& states);

// TUM as evo and rpg_trajectory_evaluation read it: "t[s] x y z qx qy qz qw", blank separated,
// seconds with 9 decimals, exact both ways. (eval/trajectory.h also detects the format and unit.)
StateTrajectory readTum(const std::string& path);
void writeTum(const std::string& path, const std::vector<NavState>& states);

std::vector<RtkSample> readRtkCsv(const std::string& path);
void writeRtkCsv(const std::string& path, const std::vector<RtkSample>& samples);

// One row of imu0/data.csv.
ImuSample parseImuRow(const CsvRow& row);
void writeImuCsv(const std::string& path, const std::vector<ImuSample>& samples);

}  // namespace hvio
