#include "io/nmea.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <fstream>

#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include "core/error.h"
#include "core/time.h"
#include "io/csv.h"

namespace hvio {
namespace {

constexpr int64_t kNsPerDay = 86400 * kNsPerSecond;
constexpr int64_t kHalfDayNs = kNsPerDay / 2;
constexpr int kHighestGgaQuality = 8;  // 0 none ... 4 RTK fixed, 5 float ... 8 simulation

// The fields of one sentence, from the address ("GPGGA", field 0) on, with where it came from.
struct Sentence {
  const std::string* file = nullptr;
  int line = 0;
  std::string type;  // "GGA" of "GPGGA"; empty for proprietary ($P...) sentences
  std::vector<std::string> fields;

  const std::string& at(size_t i) const { return fields[i]; }
  InputError error(size_t i, const std::string& name, const std::string& what) const {
    return InputError(*file, line, type + " field " + std::to_string(i) + " (" + name + ")", what);
  }
  InputError badField(size_t i, const std::string& name, const std::string& expected) const {
    return error(i, name, "'" + fields[i] + "' is not " + expected);
  }
  void expectFields(size_t n) const {
    if (fields.size() < n) {
      throw InputError(*file, line, type,
                       std::to_string(fields.size() - 1) + " fields, expected at least " +
                           std::to_string(n - 1) + " (truncated sentence?)");
    }
  }
};

bool allDigits(const std::string& s, size_t begin, size_t end) {
  return std::all_of(s.begin() + static_cast<long>(begin), s.begin() + static_cast<long>(end),
                     [](char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; });
}

// "12.5", "-3", "0.020": digits with an optional sign and decimal point, nothing else.
std::optional<double> parseDecimal(const std::string& s) {
  const size_t begin = !s.empty() && (s[0] == '-' || s[0] == '+') ? 1 : 0;
  const size_t point = s.find('.', begin);
  const size_t int_end = point == std::string::npos ? s.size() : point;
  const bool shape = allDigits(s, begin, int_end) &&
                     (point == std::string::npos || allDigits(s, point + 1, s.size())) &&
                     s.size() - begin > (point == std::string::npos ? 0u : 1u);
  if (!shape) return std::nullopt;
  errno = 0;
  const double v = std::strtod(s.c_str(), nullptr);
  if (errno == ERANGE || !std::isfinite(v)) return std::nullopt;
  return v;
}

double decimalField(const Sentence& s, size_t i, const std::string& name) {
  const std::optional<double> v = parseDecimal(s.at(i));
  if (!v) throw s.badField(i, name, "a number");
  return *v;
}

// Days since 1970-01-01, or nullopt if y-m-d is not a date of the Gregorian calendar.
std::optional<int64_t> civilDays(int year, int month, int day) {
  std::tm tm{};
  tm.tm_year = year - 1900;
  tm.tm_mon = month - 1;
  tm.tm_mday = day;
  const std::time_t t_s = timegm(&tm);
  // timegm normalizes out-of-range fields (31 April -> 1 May): a changed field was not a date.
  if (tm.tm_year != year - 1900 || tm.tm_mon != month - 1 || tm.tm_mday != day) {
    return std::nullopt;
  }
  return static_cast<int64_t>(t_s) / 86400;
}

// Checks that a line is one whole sentence "$<fields>*hh" whose checksum (XOR of the characters
// between '$' and '*') matches, and splits it.
Sentence splitSentence(const std::string& file, int line, const std::string& text) {
  Sentence s;
  s.file = &file;
  s.line = line;
  if (text[0] != '$') throw InputError(file, line, "", "not an NMEA sentence (no leading '$')");
  const size_t star = text.find('*');
  if (star == std::string::npos) {
    throw InputError(file, line, "checksum", "no '*hh' checksum at the end (truncated line?)");
  }
  const std::string stated = text.substr(star + 1);
  if (stated.size() != 2 || !std::isxdigit(static_cast<unsigned char>(stated[0])) ||
      !std::isxdigit(static_cast<unsigned char>(stated[1]))) {
    throw InputError(file, line, "checksum",
                     "'*" + stated + "' is not '*' and two hex digits (truncated line?)");
  }
  unsigned computed = 0;
  for (size_t i = 1; i < star; ++i) computed ^= static_cast<unsigned char>(text[i]);
  if (computed != std::strtoul(stated.c_str(), nullptr, 16)) {
    throw InputError(file, line, "checksum",
                     fmt::format("*{} does not match the sentence's *{:02X} (corrupted line)",
                                 stated, computed));
  }
  const std::string body = text.substr(1, star - 1);
  size_t start = 0;
  while (true) {
    const size_t comma = body.find(',', start);
    s.fields.push_back(body.substr(start, comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  const std::string& address = s.fields[0];
  if (address.size() == 5 && address[0] != 'P') s.type = address.substr(2);
  return s;
}

// "hhmmss" or "hhmmss.ss" (UTC) to ns since midnight.
int64_t timeOfDayNs(const Sentence& s, size_t i) {
  const std::string& t = s.at(i);
  const bool shape = t.size() >= 6 && allDigits(t, 0, 6) &&
                     (t.size() == 6 || (t[6] == '.' && t.size() > 7 && allDigits(t, 7, t.size())));
  const int hours = shape ? std::stoi(t.substr(0, 2)) : 0;
  const int minutes = shape ? std::stoi(t.substr(2, 2)) : 0;
  const std::optional<int64_t> seconds_ns = shape ? parseSecondsToNs(t.substr(4)) : std::nullopt;
  if (!seconds_ns || hours > 23 || minutes > 59 || *seconds_ns >= 60 * kNsPerSecond) {
    throw s.badField(i, "time", "a UTC time hhmmss.ss");
  }
  return (hours * 3600 + minutes * 60) * kNsPerSecond + *seconds_ns;
}

// "ddmm.mmmm" (latitude, degree_digits 2) or "dddmm.mmmm" (longitude, 3) and the hemisphere in
// the next field to signed degrees.
double angleDeg(const Sentence& s, size_t i, const std::string& name, size_t degree_digits,
                const std::string& positive, const std::string& negative) {
  const std::string& t = s.at(i);
  const size_t point = t.find('.');
  const size_t int_len = point == std::string::npos ? t.size() : point;
  const std::optional<double> minutes = int_len == degree_digits + 2 && allDigits(t, 0, int_len)
                                            ? parseDecimal(t.substr(degree_digits))
                                            : std::nullopt;
  const bool latitude = degree_digits == 2;
  const double deg = minutes ? std::stoi(t.substr(0, degree_digits)) + *minutes / 60.0 : 0.0;
  if (!minutes || *minutes >= 60.0 || deg > (latitude ? 90.0 : 180.0)) {
    throw s.badField(i, name, latitude ? "ddmm.mm within 90 deg" : "dddmm.mm within 180 deg");
  }
  const std::string& hemisphere = s.at(i + 1);
  if (hemisphere != positive && hemisphere != negative) {
    throw s.badField(i + 1, name + " hemisphere", positive + " or " + negative);
  }
  return hemisphere == positive ? deg : -deg;
}

// Places each time of day within 12 h of the previous one: a step back of more than 12 h is the
// next day (midnight rollover), a step forward of more than 12 h the day before (a sentence of
// 23:59:59 after one of 00:00:00 from the same epoch).
class DayWalk {
 public:
  int64_t day(int64_t tod_ns) {
    if (previous_tod_ns_) {
      const int64_t step_ns = tod_ns - *previous_tod_ns_;
      if (step_ns < -kHalfDayNs) ++day_;
      if (step_ns > kHalfDayNs) --day_;
    }
    previous_tod_ns_ = tod_ns;
    return day_;
  }

 private:
  std::optional<int64_t> previous_tod_ns_;
  int64_t day_ = 0;
};

struct Fix {
  int line = 0;
  int64_t day = 0;  // of the walk: 0 is the date of the first sentence with a time
  int64_t tod_ns = 0;
  RtkSample sample;
  bool has_std = false;
};

struct GstStd {
  int64_t day = 0;
  int64_t tod_ns = 0;
  Vec3 std_enu_m;
};

class NmeaReader {
 public:
  NmeaReader(std::string path, std::optional<int64_t> date_days)
      : path_(std::move(path)), date_days_(date_days) {}

  void read(const Sentence& s) {
    if (s.type == "GGA") {
      readGga(s);
    } else if (s.type == "RMC") {
      readRmc(s);
    } else if (s.type == "GST") {
      readGst(s);
    }
  }

  NmeaLog finish() const;

 private:
  void readGga(const Sentence& s);
  void readRmc(const Sentence& s);
  void readGst(const Sentence& s);

  std::string path_;
  std::optional<int64_t> date_days_;  // --date: overrides the RMC dates
  DayWalk walk_;
  std::vector<Fix> fixes_;
  std::optional<GstStd> pending_std_;  // a GST before the GGA of its epoch
  std::optional<int64_t> rmc_first_day_;
  int rmc_line_ = 0;
  int without_position_ = 0;
  int without_separation_ = 0;
};

void NmeaReader::readGga(const Sentence& s) {
  s.expectFields(13);  // to the geoid separation's unit; age and station of DGPS are not used
  const std::string& q = s.at(6);
  if (q.size() != 1 || q[0] < '0' || q[0] > '0' + kHighestGgaQuality) {
    throw s.badField(6, "quality", "a fix quality 0-" + std::to_string(kHighestGgaQuality));
  }
  const int quality = q[0] - '0';
  if (quality == 0 && s.at(2).empty()) {  // no fix and no position: nothing to write
    ++without_position_;
    if (!s.at(1).empty()) walk_.day(timeOfDayNs(s, 1));
    pending_std_.reset();
    return;
  }
  Fix fix;
  fix.line = s.line;
  fix.tod_ns = timeOfDayNs(s, 1);
  fix.day = walk_.day(fix.tod_ns);
  fix.sample.fix = quality;
  fix.sample.latitude_deg = angleDeg(s, 2, "latitude", 2, "N", "S");
  fix.sample.longitude_deg = angleDeg(s, 4, "longitude", 3, "E", "W");
  const double msl_m = decimalField(s, 9, "altitude");
  if (s.at(10) != "M") throw s.badField(10, "altitude unit", "M");
  double separation_m = 0.0;
  if (s.at(11).empty()) {
    ++without_separation_;
  } else {
    separation_m = decimalField(s, 11, "geoid separation");
    if (s.at(12) != "M") throw s.badField(12, "geoid separation unit", "M");
  }
  // GeographicLib's local frame takes heights above the ellipsoid, GGA gives them above the geoid.
  fix.sample.altitude_m = msl_m + separation_m;
  if (pending_std_ && pending_std_->day == fix.day && pending_std_->tod_ns == fix.tod_ns) {
    fix.sample.std_enu_m = pending_std_->std_enu_m;
    fix.has_std = true;
  }
  pending_std_.reset();
  fixes_.push_back(fix);
}

void NmeaReader::readRmc(const Sentence& s) {
  s.expectFields(10);
  if (s.at(1).empty()) return;  // a receiver without time yet
  const int64_t day = walk_.day(timeOfDayNs(s, 1));
  if (s.at(2) != "A" && s.at(2) != "V") throw s.badField(2, "status", "A or V");
  // Only a valid fix's date: a receiver may send its clock's guess before it has one.
  if (date_days_ || s.at(2) != "A") return;
  const std::string& d = s.at(9);
  std::optional<int64_t> days;
  if (d.size() == 6 && allDigits(d, 0, 6)) {
    const int yy = std::stoi(d.substr(4, 2));
    days = civilDays(yy < 80 ? 2000 + yy : 1900 + yy, std::stoi(d.substr(2, 2)),
                     std::stoi(d.substr(0, 2)));
  }
  if (!days) throw s.badField(9, "date", "a date ddmmyy");
  const int64_t first_day = *days - day;
  if (!rmc_first_day_) {
    rmc_first_day_ = first_day;
    rmc_line_ = s.line;
  } else if (*rmc_first_day_ != first_day) {
    throw s.error(9, "date",
                  "'" + d + "' disagrees with the date of line " + std::to_string(rmc_line_) +
                      " and the times since (a gap of more than 12 hours?)");
  }
}

void NmeaReader::readGst(const Sentence& s) {
  s.expectFields(9);
  if (s.at(1).empty()) return;
  GstStd gst;
  gst.tod_ns = timeOfDayNs(s, 1);
  gst.day = walk_.day(gst.tod_ns);
  if (s.at(6).empty() || s.at(7).empty() || s.at(8).empty()) return;  // no error estimate
  const auto stdField = [&](size_t i, const std::string& name) {
    const double std_m = decimalField(s, i, name);
    if (std_m < 0.0) throw s.badField(i, name, "a standard deviation (>= 0 m)");
    return std_m;
  };
  const double north_m = stdField(6, "latitude std");
  const double east_m = stdField(7, "longitude std");
  gst.std_enu_m = Vec3(east_m, north_m, stdField(8, "altitude std"));
  // The GST of an epoch comes after its GGA or before it; every GGA of the epoch (one per
  // talker) takes it.
  bool attached = false;
  for (auto it = fixes_.rbegin();
       it != fixes_.rend() && it->day == gst.day && it->tod_ns == gst.tod_ns; ++it) {
    if (!it->has_std) {
      it->sample.std_enu_m = gst.std_enu_m;
      it->has_std = true;
      attached = true;
    }
  }
  if (!attached) pending_std_ = gst;
}

NmeaLog NmeaReader::finish() const {
  if (!date_days_ && !rmc_first_day_) {
    throw InputError(path_, 0, "--date",
                     "no RMC sentence with a valid fix gives the date: give the UTC date of the "
                     "first sentence as --date YYYY-MM-DD");
  }
  const int64_t first_day = date_days_ ? *date_days_ : *rmc_first_day_;
  NmeaLog log;
  RepeatedTimes times(path_, "GGA field 1 (time)");
  int with_std = 0;
  for (const Fix& fix : fixes_) {
    RtkSample sample = fix.sample;
    sample.t_ns = (first_day + fix.day) * kNsPerDay + fix.tod_ns;
    if (!times.keep(fix.line, sample.t_ns)) continue;
    log.samples.push_back(sample);
    with_std += fix.has_std ? 1 : 0;
  }
  times.warnIfAny();
  if (log.samples.size() < 2) {
    throw InputError(path_, 0, "GGA",
                     std::to_string(log.samples.size()) +
                         " GGA sentences with a position; at least 2 are needed (the rate comes "
                         "from their spacing)");
  }
  std::vector<int64_t> steps_ns;
  for (size_t i = 1; i < log.samples.size(); ++i) {
    steps_ns.push_back(log.samples[i].t_ns - log.samples[i - 1].t_ns);
  }
  std::nth_element(steps_ns.begin(), steps_ns.begin() + static_cast<long>(steps_ns.size() / 2),
                   steps_ns.end());
  log.rate_hz = 1.0 / nsToSeconds(steps_ns[steps_ns.size() / 2]);
  if (without_separation_ > 0) {
    spdlog::warn(
        "{}: {} GGA sentences without a geoid separation: their altitude is taken as the "
        "height above the ellipsoid",
        path_, without_separation_);
  }
  spdlog::info(
      "{}: {} GGA positions at {:.3g} Hz, {} with a GST std (the others 0: unknown), {} "
      "without a position skipped",
      path_, log.samples.size(), log.rate_hz, with_std, without_position_);
  return log;
}

}  // namespace

int64_t parseIsoDateDays(const std::string& text, const std::string& field) {
  const bool shape = text.size() == 10 && text[4] == '-' && text[7] == '-' &&
                     allDigits(text, 0, 4) && allDigits(text, 5, 7) && allDigits(text, 8, 10);
  const int year = shape ? std::stoi(text.substr(0, 4)) : 0;
  const std::optional<int64_t> days =
      shape && year >= 1970 && year < 2200
          ? civilDays(year, std::stoi(text.substr(5, 2)), std::stoi(text.substr(8, 2)))
          : std::nullopt;
  if (!days) {
    throw InputError(field, 0, field, "'" + text + "' is not a UTC date YYYY-MM-DD (1970-2199)");
  }
  return *days;
}

NmeaLog readNmeaLog(const std::string& path, std::optional<int64_t> date_days) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "cannot open file");
  NmeaReader reader(path, date_days);
  std::string raw;
  int line = 0;
  while (std::getline(in, raw)) {
    ++line;
    const size_t begin = raw.find_first_not_of(" \t\r");
    if (begin == std::string::npos) continue;
    const size_t end = raw.find_last_not_of(" \t\r");
    reader.read(splitSentence(path, line, raw.substr(begin, end - begin + 1)));
  }
  return reader.finish();
}

}  // namespace hvio
