// The sensor.yaml readers: the first byte picks the camera, IMU or RTK reader, the rest is the
// file; then the whole dataset is opened with it as cam0's, imu0's or rtk0's sensor.yaml.
#include "core/error.h"
#include "fuzz_input.h"
#include "io/asl_reader.h"
#include "io/sensor_yaml.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const int which = data[0] % 3;
  static const char* const kFiles[] = {"cam0/sensor.yaml", "imu0/sensor.yaml", "rtk0/sensor.yaml"};
  const std::string path = hvio::fuzz::inputFile("sensor.yaml", data + 1, size - 1).string();
  try {
    if (which == 0) hvio::readCameraSensorYaml(path);
    if (which == 1) hvio::readImuSensorYaml(path);
    if (which == 2) hvio::readRtkSensorYaml(path);
  } catch (const hvio::InputError&) {
  }
  const hvio::fuzz::ReplacedFile replaced(kFiles[which], data + 1, size - 1);
  try {
    hvio::AslDataset reader(hvio::fuzz::templateDataset().string());
  } catch (const hvio::InputError&) {
  }
  return 0;
}
