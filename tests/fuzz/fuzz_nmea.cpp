// `hvio import nmea`'s reader, with the date from the log's RMC sentences or given.
#include "core/error.h"
#include "fuzz_input.h"
#include "io/nmea.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = hvio::fuzz::inputFile("log.nmea", data, size).string();
  for (const std::optional<int64_t> date :
       {std::optional<int64_t>(), std::optional<int64_t>(20444)}) {
    try {
      hvio::readNmeaLog(path, date);
    } catch (const hvio::InputError&) {
    }
  }
  return 0;
}
