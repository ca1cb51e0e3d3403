// `hvio eval`'s trajectory reader (TUM or EuRoC/ASL csv, told apart by their content).
#include "core/error.h"
#include "eval/trajectory.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = hvio::fuzz::inputFile("trajectory.tum", data, size).string();
  try {
    hvio::eval::readTrajectoryFile(path);
  } catch (const hvio::InputError&) {
  }
  return 0;
}
