// NMEA 0183 logs of a GNSS (RTK) receiver to the rows of rtk0/data.csv (DESIGN §4). The rules
// (talkers, checksums, date, midnight, altitude, std) are in README.md, Formats.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/measurements.h"

namespace hvio {

// Days since 1970-01-01 of the UTC date "YYYY-MM-DD" (years 1970-2199); InputError naming field
// (e.g. "--date") if it is not a calendar date.
int64_t parseIsoDateDays(const std::string& text, const std::string& field);

struct NmeaLog {
  std::vector<RtkSample> samples;  // one per GGA sentence with a position, times increasing
  double rate_hz = 0.0;            // 1 / the median step between samples
};

// Reads the GGA sentences of any talker (GP, GN, GL, GA, BD, ...): fix = GGA quality, altitude =
// ellipsoidal height (MSL altitude + geoid separation), std east/north/up from a GST sentence of
// the same time, else 0 (unknown). Times are UTC: the time of day of each sentence, placed within
// 12 h of the previous sentence's (midnight rollover), on the date of date_days (the UTC date of
// the first sentence with a time, which overrides RMC) or else of the RMC sentences with a valid
// fix. A GGA at the time of the one before is dropped with a warning (RepeatedTimes). Other
// sentences are ignored. Throws InputError naming file, line and field for a line that is not a
// whole sentence with a matching checksum (a truncated line has none), a bad field, a decreasing
// time, RMC dates that disagree, no date, or fewer than two GGA positions.
NmeaLog readNmeaLog(const std::string& path, std::optional<int64_t> date_days);

}  // namespace hvio
