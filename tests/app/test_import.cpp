// `hvio import nmea`: an NMEA log into an ASL folder that the dataset readers load and `hvio eval`
// evaluates against; bad logs and arguments exit 2 naming the file and what is wrong, and write
// nothing.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "cli_runner.h"
#include "io/asl_files.h"
#include "io/asl_reader.h"
#include "io/sensor_yaml.h"

namespace hvio {
namespace {

// GN talker, RTK fixed then float, one GST, 5 Hz across midnight; the date from RMC. Checksums
// computed apart, with Python's functools.reduce over XOR.
const char* const kLog =
    "$GNRMC,235959.60,A,4807.03800,N,01131.00000,E,0.0,,201226,,,R*7D\r\n"
    "$GNGGA,235959.60,4807.03800,N,01131.00000,E,4,12,0.6,545.4,M,46.9,M,1.0,0000*53\r\n"
    "$GNGST,235959.60,0.01,0.02,0.01,0.0,0.012,0.011,0.025*78\r\n"
    "$GNGGA,235959.80,4807.03810,N,01131.00000,E,4,12,0.6,545.5,M,46.9,M,1.0,0000*5D\r\n"
    "$GPGSV,1,1,01,03,03,111,00*49\r\n"
    "$GNGGA,000000.00,4807.03820,N,01131.00000,E,5,12,0.6,545.6,M,46.9,M,1.0,0000*55\r\n";

TEST(ImportNmea, WritesAnRtkFolderTheReadersLoad) {
  const test::TempDir tmp;
  test::writeText(tmp / "log.nmea", kLog);
  const test::CliResult r =
      test::runHvio("import nmea " + (tmp / "log.nmea") + " --out " + (tmp / "ds"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, (tmp / "ds") + "\n");
  const AslLayout layout(tmp / "ds");
  const std::vector<RtkSample> rtk = readRtkCsv(layout.rtk() + "/data.csv");
  ASSERT_EQ(rtk.size(), 3u);
  // 2026-12-20 23:59:59.6 UTC = 20807 days + 86399.6 s after the epoch.
  EXPECT_EQ(rtk[0].t_ns, 1'797'811'199'600'000'000);
  EXPECT_EQ(rtk[2].t_ns, 1'797'811'200'000'000'000);
  EXPECT_NEAR(rtk[0].latitude_deg, 48.1173, 1e-10);
  EXPECT_NEAR(rtk[0].altitude_m, 592.3, 1e-4);
  EXPECT_EQ(rtk[0].fix, 4);
  EXPECT_EQ(rtk[2].fix, 5);
  EXPECT_TRUE(rtk[0].std_enu_m.isApprox(Vec3(0.011, 0.012, 0.025), 1e-9));
  EXPECT_EQ(rtk[1].std_enu_m, Vec3::Zero());
  const RtkCalibration calib = readRtkSensorYaml(layout.rtk() + "/sensor.yaml");
  EXPECT_DOUBLE_EQ(calib.rate_hz, 5.0);
  EXPECT_EQ(calib.p_b_antenna, Vec3::Zero());
  // hvio eval against it: 0.0001' of latitude is 0.185 m north at 48 deg (a meridian minute is
  // 1853 m there), and the altitude climbs 0.1 m per fix; the float fix is not used.
  test::writeText(tmp / "run/trajectory.tum",
                  "1797811199.6 0 0 0 0 0 0 1\n1797811199.8 0 0.185 0.1 0 0 0 1\n"
                  "1797811200.0 0 0.370 0.2 0 0 0 1\n");
  const test::CliResult eval = test::runHvio("eval --dataset " + (tmp / "ds") + " --run " +
                                             (tmp / "run") + " --align none --no-plots");
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  const std::string metrics = test::readText(tmp / "run/eval/metrics.json");
  EXPECT_NE(metrics.find("\"rtk_rows\": 3,"), std::string::npos) << metrics;
  EXPECT_NE(metrics.find("\"rtk_rows_skipped_not_fixed\": 1,"), std::string::npos) << metrics;
  const size_t ate = metrics.find("\"norm\": ", metrics.find("\"ate_rmse_m\""));
  ASSERT_NE(ate, std::string::npos) << metrics;
  EXPECT_LT(std::stod(metrics.substr(ate + 8)), 0.002) << metrics;
  // A second import replaces the first (the folder is hvio's).
  EXPECT_EQ(test::runHvio("import nmea " + (tmp / "log.nmea") + " --out " + (tmp / "ds") +
                          " --date 2026-12-20")
                .exit_code,
            0);
}

TEST(ImportNmea, BadLogsAndArgumentsExitTwoAndWriteNothing) {
  const test::TempDir tmp;
  std::string bad_checksum = kLog;
  bad_checksum.replace(bad_checksum.find("545.5"), 5, "545.7");
  test::writeText(tmp / "checksum.nmea", bad_checksum);
  const std::string log(kLog);
  test::writeText(tmp / "truncated.nmea", log.substr(0, log.size() - 20));
  test::writeText(tmp / "no_rmc.nmea", log.substr(log.find('\n') + 1));
  struct Case {
    std::string args;
    std::string message;
  };
  for (const Case& c : {
           Case{tmp / "checksum.nmea", "checksum.nmea:4: field 'checksum': *5D does not match"},
           Case{tmp / "truncated.nmea", "truncated.nmea:6: field 'checksum': no '*hh' checksum"},
           Case{tmp / "no_rmc.nmea", "no_rmc.nmea: field '--date': no RMC sentence"},
           Case{tmp / "no_rmc.nmea --date 2026-12-32", "--date: field '--date': '2026-12-32'"},
           Case{tmp / "missing.nmea", "missing.nmea: cannot open file"},
       }) {
    const test::CliResult r = test::runHvio("import nmea " + c.args + " --out " + (tmp / "ds"));
    EXPECT_EQ(r.exit_code, 2) << c.args;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(tmp / "ds")) << c.args;
    EXPECT_FALSE(test::hasSiblingLeftovers(tmp / "ds")) << c.args;
  }
  EXPECT_EQ(test::runHvio("import").exit_code, 2);
  EXPECT_EQ(test::runHvio("import nmea --out " + (tmp / "ds")).exit_code, 2);
  test::writeText(tmp / "ok.nmea", kLog);
  test::writeText(tmp / "precious/file.txt", "keep me");
  const test::CliResult r =
      test::runHvio("import nmea " + (tmp / "ok.nmea") + " --out " + (tmp / "precious"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("refusing to replace it"), std::string::npos) << r.err;
  EXPECT_EQ(test::readText(tmp / "precious/file.txt"), "keep me");
}

}  // namespace
}  // namespace hvio
