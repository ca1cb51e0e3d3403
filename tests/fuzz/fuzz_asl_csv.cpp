// The ASL dataset reader on a damaged CSV: the first byte picks imu0, cam0, cam1, rtk0 or the
// ground truth's data.csv, the rest replaces it, and the whole dataset is read as `hvio run` does.
#include "core/error.h"
#include "fuzz_input.h"
#include "io/asl_files.h"
#include "io/asl_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  static const char* const kFiles[] = {"imu0/data.csv", "cam0/data.csv", "cam1/data.csv",
                                       "rtk0/data.csv", "state_groundtruth_estimate0/data.csv"};
  const std::string file = kFiles[data[0] % 5];
  const hvio::fuzz::ReplacedFile replaced(file, data + 1, size - 1);
  const std::string dataset = hvio::fuzz::templateDataset().string();
  try {
    hvio::AslDataset reader(dataset);
    while (reader.next()) {
    }
    if (data[0] % 5 == 4) hvio::readStateCsv(dataset + "/mav0/" + file);
  } catch (const hvio::InputError&) {
  }
  return 0;
}
