#include "eval/geodetic.h"

#include <optional>

#include <spdlog/spdlog.h>

#include "core/error.h"

namespace hvio::eval {

const char* toString(EvalFrame frame) { return frame == EvalFrame::kNed ? "ned" : "enu"; }

Mat3 nedFromEnu() {
  Mat3 C;
  C << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  return C;
}

Mat3 frameFromEnu(EvalFrame frame) {
  return frame == EvalFrame::kNed ? nedFromEnu() : Mat3::Identity();
}

LocalEnu::LocalEnu(double latitude_deg, double longitude_deg, double altitude_m)
    : local_(latitude_deg, longitude_deg, altitude_m, GeographicLib::Geocentric::WGS84()) {}

Vec3 LocalEnu::toEnu(double latitude_deg, double longitude_deg, double altitude_m) const {
  Vec3 p;
  local_.Forward(latitude_deg, longitude_deg, altitude_m, p.x(), p.y(), p.z());
  return p;
}

RtkTrack rtkTrack(const std::vector<RtkSample>& samples, const std::string& path) {
  RtkTrack track;
  track.rows_total = samples.size();
  std::optional<LocalEnu> local;
  for (const RtkSample& s : samples) {
    if (s.fix != static_cast<int>(RtkFix::kFixed)) {
      ++track.rows_not_fixed;
      continue;
    }
    if (!local) {
      local.emplace(s.latitude_deg, s.longitude_deg, s.altitude_m);
      track.origin_latitude_deg = s.latitude_deg;
      track.origin_longitude_deg = s.longitude_deg;
      track.origin_altitude_m = s.altitude_m;
    }
    track.t_ns.push_back(s.t_ns);
    track.p_enu_antenna.push_back(local->toEnu(s.latitude_deg, s.longitude_deg, s.altitude_m));
    track.std_enu_m.push_back(s.std_enu_m);
  }
  if (track.t_ns.empty()) {
    throw InputError(path, 0, "column 5 (fix)",
                     "no RTK-fixed row (fix = 4) among " + std::to_string(samples.size()));
  }
  if (track.rows_not_fixed > 0) {
    spdlog::info("{}: skipped {} of {} rows that are not RTK fixed", path, track.rows_not_fixed,
                 track.rows_total);
  }
  return track;
}

}  // namespace hvio::eval
