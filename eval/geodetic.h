// RTK fixes to the local evaluation frame: GeographicLib::LocalCartesian (WGS84) east-north-up
// at the first RTK-fixed sample, and the fixed rotation to north-east-down.
#pragma once

#include <string>
#include <vector>

#include <GeographicLib/LocalCartesian.hpp>

#include "core/measurements.h"
#include "core/types.h"

namespace hvio::eval {

enum class EvalFrame { kEnu, kNed };
const char* toString(EvalFrame frame);

// C_ned_enu: x north = y east-north-up's north, y east, z down = -up (a proper rotation).
Mat3 nedFromEnu();
// The rotation that re-expresses ENU vectors in the evaluation frame.
Mat3 frameFromEnu(EvalFrame frame);

class LocalEnu {
 public:
  LocalEnu(double latitude_deg, double longitude_deg, double altitude_m);
  Vec3 toEnu(double latitude_deg, double longitude_deg, double altitude_m) const;

 private:
  GeographicLib::LocalCartesian local_;
};

// RTK antenna positions in local ENU; only RTK-fixed rows (fix == 4) are kept.
struct RtkTrack {
  std::vector<int64_t> t_ns;
  std::vector<Vec3> p_enu_antenna;
  std::vector<Vec3> std_enu_m;  // the std columns: standard deviation east, north, up
  double origin_latitude_deg = 0.0;
  double origin_longitude_deg = 0.0;
  double origin_altitude_m = 0.0;
  size_t rows_total = 0;
  size_t rows_not_fixed = 0;  // skipped: float, DGPS, single or no fix
  double latency_s = 0.0;     // rtk0/sensor.yaml latency_s, taken off every row's time
};

// Throws InputError(path, ...) when no row is RTK fixed.
RtkTrack rtkTrack(const std::vector<RtkSample>& samples, const std::string& path);

}  // namespace hvio::eval
