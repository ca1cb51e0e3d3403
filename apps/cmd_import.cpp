#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "apps/commands.h"
#include "io/asl_writer.h"
#include "io/nmea.h"

namespace hvio::app {
namespace {

struct ImportNmeaOptions {
  std::string log;
  std::string out;
  std::string date;
};

void runImportNmea(const ImportNmeaOptions& options) {
  std::optional<int64_t> date_days;
  if (!options.date.empty()) date_days = parseIsoDateDays(options.date, "--date");
  const NmeaLog log = readNmeaLog(options.log, date_days);
  RtkCalibration calibration;
  calibration.rate_hz = log.rate_hz;
  writeRtkDataset(options.out, calibration, log.samples,
                  "RTK antenna from NMEA GGA; T_BS is identity: set the antenna lever arm");
  std::cout << options.out << "\n";
}

}  // namespace

void addImportCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("import", "turn a recording into an ASL folder");
  cmd->require_subcommand(1);
  auto nmea_options = std::make_shared<ImportNmeaOptions>();
  CLI::App* nmea = cmd->add_subcommand(
      "nmea", "NMEA 0183 log (GGA, date from RMC, std from GST) -> DIR/mav0/rtk0");
  nmea->add_option("LOG", nmea_options->log, "NMEA log file")->required();
  nmea->add_option("--out", nmea_options->out, "output ASL folder")->required();
  nmea->add_option("--date", nmea_options->date,
                   "UTC date YYYY-MM-DD of the log's first sentence; overrides the RMC dates "
                   "(needed when there is no RMC with a valid fix)");
  nmea->callback([nmea_options] { runImportNmea(*nmea_options); });
}

}  // namespace hvio::app
