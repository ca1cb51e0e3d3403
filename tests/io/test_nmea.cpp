#include "io/nmea.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "core/error.h"
#include "test_utils.h"

namespace hvio {
namespace {

constexpr int64_t kNsPerDay = 86'400'000'000'000;
constexpr int64_t k1994_03_23 = 8847;   // days since 1970-01-01
constexpr int64_t k2026_12_20 = 20807;  // days since 1970-01-01

// "$<body>*hh" with the checksum: the XOR of the body's characters.
std::string nmea(const std::string& body) {
  unsigned checksum = 0;
  for (const char c : body) checksum ^= static_cast<unsigned char>(c);
  char hex[3];
  std::snprintf(hex, sizeof hex, "%02X", checksum);
  return "$" + body + "*" + hex;
}

const std::string kGgaRest = "4807.038,N,01131.000,E,4,08,0.9,545.4,M,46.9,M,,";

std::string gga(const std::string& time, const std::string& rest = kGgaRest,
                const std::string& talker = "GP") {
  return nmea(talker + "GGA," + time + "," + rest);
}

std::string writeLog(const test::TempDir& tmp, const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& line : lines) text += line + "\r\n";
  test::writeText(tmp / "log.nmea", text);
  return tmp / "log.nmea";
}

NmeaLog read(const test::TempDir& tmp, const std::vector<std::string>& lines,
             std::optional<int64_t> date_days = k2026_12_20) {
  return readNmeaLog(writeLog(tmp, lines), date_days);
}

int64_t utcNs(int64_t days, int hours, int minutes, double seconds) {
  return days * kNsPerDay + (hours * 3600 + minutes * 60) * 1'000'000'000LL +
         static_cast<int64_t>(seconds * 1e9 + 0.5);
}

// The GGA and RMC examples of the NMEA 0183 references, checksums as published (*47, *6A).
TEST(Nmea, PublishedSentencesGiveHandComputedValues) {
  test::TempDir tmp;
  const NmeaLog log = read(tmp,
                           {"$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47",
                            "$GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W*6A",
                            gga("123520", "4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,")},
                           std::nullopt);
  ASSERT_EQ(log.samples.size(), 2u);
  const RtkSample& s = log.samples[0];
  EXPECT_EQ(s.t_ns, utcNs(k1994_03_23, 12, 35, 19));
  EXPECT_DOUBLE_EQ(s.latitude_deg, 48.0 + 7.038 / 60.0);  // 48.1173
  EXPECT_DOUBLE_EQ(s.longitude_deg, 11.0 + 31.0 / 60.0);  // 11.516667
  EXPECT_DOUBLE_EQ(s.altitude_m, 545.4 + 46.9);           // ellipsoidal: MSL + geoid separation
  EXPECT_EQ(s.fix, 1);
  EXPECT_EQ(s.std_enu_m, Vec3::Zero());  // no GST: unknown
  EXPECT_EQ(log.samples[1].t_ns, utcNs(k1994_03_23, 12, 35, 20));
  EXPECT_DOUBLE_EQ(log.rate_hz, 1.0);
}

TEST(Nmea, AnyTalkerHemispheresAndFixQualities) {
  test::TempDir tmp;
  const NmeaLog log = read(
      tmp, {gga("000001.00", kGgaRest, "GN"), gga("000002.00", kGgaRest, "GL"),
            gga("000003.00", kGgaRest, "GA"), gga("000004.00", kGgaRest, "BD"),
            gga("000005.00", "3351.3456,S,15112.6000,W,5,12,0.7,10.0,M,-20.5,M,1.2,0031", "GB"),
            nmea("GPGSV,3,1,11,03,03,111,00,04,15,270,00,06,01,010,00,13,06,292,00"),
            nmea("PUBX,00,000006.00,4807.038,N,01131.000,E"), nmea("GNVTG,,T,,M,0.0,N,0.0,K,A")});
  ASSERT_EQ(log.samples.size(), 5u);
  for (size_t i = 0; i < 4; ++i) EXPECT_EQ(log.samples[i].fix, 4);
  const RtkSample& south_west = log.samples[4];
  EXPECT_EQ(south_west.t_ns, utcNs(k2026_12_20, 0, 0, 5.0));
  EXPECT_DOUBLE_EQ(south_west.latitude_deg, -(33.0 + 51.3456 / 60.0));
  EXPECT_DOUBLE_EQ(south_west.longitude_deg, -(151.0 + 12.6 / 60.0));
  EXPECT_DOUBLE_EQ(south_west.altitude_m, 10.0 - 20.5);
  EXPECT_EQ(south_west.fix, 5);
}

TEST(Nmea, GstGivesTheStdOfItsEpochBeforeOrAfterTheGga) {
  test::TempDir tmp;
  const NmeaLog log = read(
      tmp, {gga("120000.00"), nmea("GPGST,120000.00,0.006,0.023,0.020,273.6,0.023,0.020,0.031"),
            nmea("GPGST,120000.20,0.006,0.023,0.020,273.6,0.011,0.012,0.013"), gga("120000.20"),
            nmea("GPGST,120000.30,0.006,0.023,0.020,273.6,0.5,0.5,0.5"), gga("120000.40"),
            nmea("GPGST,120000.40,0.006,,,,,,")});
  ASSERT_EQ(log.samples.size(), 3u);
  // GST: field 6 latitude (north), 7 longitude (east), 8 altitude (up) std.
  EXPECT_TRUE(log.samples[0].std_enu_m.isApprox(Vec3(0.020, 0.023, 0.031)));
  EXPECT_TRUE(log.samples[1].std_enu_m.isApprox(Vec3(0.012, 0.011, 0.013)));
  EXPECT_EQ(log.samples[2].std_enu_m, Vec3::Zero());  // its GST (0.3 s) is another epoch's
  EXPECT_DOUBLE_EQ(log.rate_hz, 5.0);                 // median of 0.2 s steps
  // Two talkers in one epoch: the GST after both goes to the GGA that is kept, the first.
  const NmeaLog talkers = read(
      tmp, {gga("120000.00", kGgaRest, "GP"), gga("120000.00", kGgaRest, "GN"),
            nmea("GNGST,120000.00,0.006,0.023,0.020,273.6,0.023,0.020,0.031"), gga("120000.20")});
  ASSERT_EQ(talkers.samples.size(), 2u);
  EXPECT_TRUE(talkers.samples[0].std_enu_m.isApprox(Vec3(0.020, 0.023, 0.031)));
}

TEST(Nmea, MidnightRollsOverToTheNextDay) {
  test::TempDir tmp;
  const std::vector<std::string> lines = {
      gga("235959.80"), nmea("GPRMC,235959.80,A,4807.038,N,01131.000,E,0.0,0.0,201226,,,D"),
      gga("235959.90"),
      // The RMC of midnight before its GGA, and a late GST of the epoch before it.
      nmea("GPRMC,000000.00,A,4807.038,N,01131.000,E,0.0,0.0,211226,,,D"),
      nmea("GPGST,235959.90,0.006,0.023,0.020,273.6,0.01,0.02,0.03"), gga("000000.00"),
      gga("000000.10")};
  for (const std::optional<int64_t> date : {std::optional<int64_t>(), std::optional(k2026_12_20)}) {
    const NmeaLog log = read(tmp, lines, date);
    ASSERT_EQ(log.samples.size(), 4u);
    EXPECT_EQ(log.samples[0].t_ns, utcNs(k2026_12_20, 23, 59, 59.8));
    EXPECT_EQ(log.samples[2].t_ns, utcNs(k2026_12_20 + 1, 0, 0, 0.0));
    EXPECT_EQ(log.samples[3].t_ns - log.samples[1].t_ns, 200'000'000);
    EXPECT_TRUE(log.samples[1].std_enu_m.isApprox(Vec3(0.02, 0.01, 0.03)));
    EXPECT_DOUBLE_EQ(log.rate_hz, 10.0);
  }
}

TEST(Nmea, DateOverridesRmc) {
  test::TempDir tmp;
  // A receiver's wrong date (week rollover: 1999) and an unreadable one do not matter with --date.
  const NmeaLog log =
      read(tmp,
           {nmea("GPRMC,120000.00,A,4807.038,N,01131.000,E,0.0,0.0,050499,,,A"), gga("120000.00"),
            nmea("GPRMC,120001.00,A,4807.038,N,01131.000,E,0.0,0.0,xx,,,A"), gga("120001.00")},
           k2026_12_20);
  EXPECT_EQ(log.samples[0].t_ns, utcNs(k2026_12_20, 12, 0, 0.0));
  // Without --date the date is the first valid RMC's; a void (V) RMC's date is not used.
  const NmeaLog rmc =
      read(tmp,
           {nmea("GPRMC,120000.00,V,,,,,,,010180,,,N"), gga("120000.00"),
            nmea("GPRMC,120001.00,A,4807.038,N,01131.000,E,0.0,0.0,201226,,,A"), gga("120001.00")},
           std::nullopt);
  EXPECT_EQ(rmc.samples[0].t_ns, utcNs(k2026_12_20, 12, 0, 0.0));
}

TEST(Nmea, RepeatsNoFixesAndMissingSeparation) {
  test::TempDir tmp;
  const NmeaLog log =
      read(tmp, {gga("120000.00", kGgaRest, "GP"),
                 gga("120000.00", "4807.040,N,01131.000,E,4,08,0.9,545.4,M,46.9,M,,", "GN"),
                 gga("120000.10", ",,,,0,00,99.99,,,,,,"), gga("120000.20", kGgaRest),
                 gga("120000.30", "4807.038,N,01131.000,E,0,08,0.9,545.4,M,,,,"),
                 gga("", ",,,,0,,,,,,,,")});
  ASSERT_EQ(log.samples.size(), 3u);  // the repeat and the two GGAs without a position dropped
  EXPECT_DOUBLE_EQ(log.samples[0].latitude_deg, 48.0 + 7.038 / 60.0);  // the first at 12:00:00
  EXPECT_EQ(log.samples[2].fix, 0);  // no fix, but a position: kept for the evaluator to count
  EXPECT_DOUBLE_EQ(log.samples[2].altitude_m, 545.4);  // no geoid separation: taken as is
}

TEST(Nmea, IsoDates) {
  EXPECT_EQ(parseIsoDateDays("1970-01-01", "--date"), 0);
  EXPECT_EQ(parseIsoDateDays("2026-12-20", "--date"), k2026_12_20);
  EXPECT_EQ(parseIsoDateDays("2024-02-29", "--date"), 19782);
  for (const char* bad : {"2026-02-29", "2026-13-01", "2026-00-10", "2026-1-01", "1969-12-31",
                          "2200-01-01", "26-12-20", "2026/12/20", "", "2026-12-20x"}) {
    const InputError e = test::expectInputError([&] { parseIsoDateDays(bad, "--date"); });
    EXPECT_EQ(e.field(), "--date") << bad;
  }
}

struct BadLog {
  std::vector<std::string> lines;
  int line;
  std::string field;
  std::string what;  // part of the message
  std::optional<int64_t> date = k2026_12_20;
};

TEST(Nmea, EveryBadLineNamesTheFileLineAndField) {
  const std::string good = gga("120000.00");
  const std::string rest_after_quality = ",08,0.9,545.4,M,46.9,M,,";
  const std::vector<BadLog> cases = {
      {{good, "GPGGA,120001.00," + kGgaRest + "*47"}, 2, "", "no leading '$'"},
      {{good, "$GPGGA,120001.00,4807.038,N,0113"}, 2, "checksum", "truncated line"},
      {{good, "$GPGGA,120001.00," + kGgaRest + "*4"}, 2, "checksum", "two hex digits"},
      {{good, "$GPGGA,120001.00," + kGgaRest + "*ZZ"}, 2, "checksum", "two hex digits"},
      {{good, gga("120001.00") + "$GPGGA"}, 2, "checksum", "two hex digits"},
      {{good, "$GPGGA,120001.00," + kGgaRest + "*00"}, 2, "checksum", "does not match"},
      {{good, nmea("GPGGA,120001.00,4807.038,N,01131.000,E,4,08")}, 2, "GGA", "truncated"},
      {{good, gga("120001.00", "4807.038,N,01131.000,E,x" + rest_after_quality)},
       2,
       "GGA field 6 (quality)",
       "'x' is not a fix quality 0-8"},
      {{good, gga("120001.00", "4807.038,N,01131.000,E,9" + rest_after_quality)},
       2,
       "GGA field 6 (quality)",
       ""},
      {{gga("1200")}, 1, "GGA field 1 (time)", "hhmmss"},
      {{gga("240000.00")}, 1, "GGA field 1 (time)", ""},
      {{gga("126000.00")}, 1, "GGA field 1 (time)", ""},
      {{gga("120060.00")}, 1, "GGA field 1 (time)", ""},
      {{gga("12000a.00")}, 1, "GGA field 1 (time)", ""},
      {{gga("120000.")}, 1, "GGA field 1 (time)", ""},
      {{gga("120000", "48x7.038,N,01131.000,E,4" + rest_after_quality)},
       1,
       "GGA field 2 (latitude)",
       "ddmm.mm within 90 deg"},
      {{gga("120000", "9100.000,N,01131.000,E,4" + rest_after_quality)},
       1,
       "GGA field 2 (latitude)",
       ""},
      {{gga("120000", "4860.000,N,01131.000,E,4" + rest_after_quality)},
       1,
       "GGA field 2 (latitude)",
       ""},
      {{gga("120000", ",,,,4" + rest_after_quality)}, 1, "GGA field 2 (latitude)", "''"},
      {{gga("120000", "4807.038,X,01131.000,E,4" + rest_after_quality)},
       1,
       "GGA field 3 (latitude hemisphere)",
       "N or S"},
      {{gga("120000", "4807.038,N,1131.000,E,4" + rest_after_quality)},
       1,
       "GGA field 4 (longitude)",
       "dddmm.mm within 180 deg"},
      {{gga("120000", "4807.038,N,18100.000,E,4" + rest_after_quality)},
       1,
       "GGA field 4 (longitude)",
       ""},
      {{gga("120000", "4807.038,N,01131.000,N,4" + rest_after_quality)},
       1,
       "GGA field 5 (longitude hemisphere)",
       "E or W"},
      {{gga("120000", "4807.038,N,01131.000,E,4,08,0.9,54x,M,46.9,M,,")},
       1,
       "GGA field 9 (altitude)",
       "a number"},
      {{gga("120000", "4807.038,N,01131.000,E,4,08,0.9,,M,46.9,M,,")},
       1,
       "GGA field 9 (altitude)",
       ""},
      {{gga("120000", "4807.038,N,01131.000,E,4,08,0.9,545.4,F,46.9,M,,")},
       1,
       "GGA field 10 (altitude unit)",
       "not M"},
      {{gga("120000", "4807.038,N,01131.000,E,4,08,0.9,545.4,M,4.6.9,M,,")},
       1,
       "GGA field 11 (geoid separation)",
       ""},
      {{gga("120000", "4807.038,N,01131.000,E,4,08,0.9,545.4,M,46.9,F,,")},
       1,
       "GGA field 12 (geoid separation unit)",
       ""},
      {{good, gga("115959.00")}, 2, "GGA field 1 (time)", "decreases"},
      {{nmea("GPRMC,120000.00,A,4807.038,N")}, 1, "RMC", "truncated"},
      {{nmea("GPRMC,1200,A,4807.038,N,01131.000,E,0.0,0.0,201226")}, 1, "RMC field 1 (time)", ""},
      {{nmea("GPRMC,120000.00,X,4807.038,N,01131.000,E,0.0,0.0,201226")},
       1,
       "RMC field 2 (status)",
       "A or V"},
      {{nmea("GPRMC,120000.00,A,4807.038,N,01131.000,E,0.0,0.0,320394")},
       1,
       "RMC field 9 (date)",
       "ddmmyy",
       std::nullopt},
      {{nmea("GPRMC,120000.00,A,4807.038,N,01131.000,E,0.0,0.0,2303")},
       1,
       "RMC field 9 (date)",
       "",
       std::nullopt},
      {{nmea("GPRMC,120000.00,A,4807.038,N,01131.000,E,0.0,0.0,201226"), good,
        nmea("GPRMC,120001.00,A,4807.038,N,01131.000,E,0.0,0.0,211226")},
       3,
       "RMC field 9 (date)",
       "disagrees with the date of line 1",
       std::nullopt},
      {{nmea("GPGST,120000.00,0.006,0.023")}, 1, "GST", "truncated"},
      {{nmea("GPGST,12000x,0.006,0.023,0.020,273.6,0.023,0.020,0.031")},
       1,
       "GST field 1 (time)",
       ""},
      {{nmea("GPGST,120000.00,0.006,0.023,0.020,273.6,0.0x3,0.020,0.031")},
       1,
       "GST field 6 (latitude std)",
       "a number"},
      {{nmea("GPGST,120000.00,0.006,0.023,0.020,273.6,0.023,-0.020,0.031")},
       1,
       "GST field 7 (longitude std)",
       "a standard deviation"},
      {{nmea("GPGST,120000.00,0.006,0.023,0.020,273.6,0.023,0.020,inf")},
       1,
       "GST field 8 (altitude std)",
       ""},
  };
  test::TempDir tmp;
  for (const BadLog& c : cases) {
    const std::string path = writeLog(tmp, c.lines);
    const InputError e = test::expectInputError([&] { readNmeaLog(path, c.date); });
    EXPECT_EQ(e.file(), path) << c.lines.back();
    EXPECT_EQ(e.line(), c.line) << c.lines.back() << ": " << e.what();
    EXPECT_EQ(e.field(), c.field) << c.lines.back() << ": " << e.what();
    EXPECT_NE(std::string(e.what()).find(c.what), std::string::npos)
        << c.lines.back() << ": " << e.what();
  }
}

TEST(Nmea, WholeLogErrors) {
  test::TempDir tmp;
  EXPECT_NE(std::string(test::expectInputError([&] {
                          readNmeaLog(tmp / "missing.nmea", k2026_12_20);
                        }).what())
                .find("cannot open file"),
            std::string::npos);
  {  // no RMC and no --date
    const InputError e = test::expectInputError([&] {
      read(tmp, {gga("120000.00"), gga("120001.00")}, std::nullopt);
    });
    EXPECT_EQ(e.field(), "--date");
    EXPECT_EQ(e.file(), tmp / "log.nmea");
  }
  {  // a void RMC gives no date either
    const InputError e = test::expectInputError([&] {
      read(tmp, {nmea("GPRMC,120000.00,V,,,,,,,201226,,,N"), gga("120000.00"), gga("120001.00")},
           std::nullopt);
    });
    EXPECT_EQ(e.field(), "--date");
  }
  for (const std::vector<std::string>& too_few :
       {std::vector<std::string>{}, {gga("120000.00")}, {gga("120000.00"), gga("120000.00")}}) {
    const InputError e = test::expectInputError([&] { read(tmp, too_few); });
    EXPECT_EQ(e.field(), "GGA");
    EXPECT_NE(std::string(e.what()).find("at least 2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hvio
