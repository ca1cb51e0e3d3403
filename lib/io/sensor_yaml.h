// EuRoC/ASL sensor.yaml files: T_BS plus the camera, IMU or RTK keys of DESIGN §4.
#pragma once

#include <string>

#include "core/calibration.h"

namespace hvio {

CameraCalibration readCameraSensorYaml(const std::string& path);
ImuCalibration readImuSensorYaml(const std::string& path);
RtkCalibration readRtkSensorYaml(const std::string& path);

void writeCameraSensorYaml(const std::string& path, const CameraCalibration& calib,
                           const std::string& comment);
void writeImuSensorYaml(const std::string& path, const ImuCalibration& calib,
                        const std::string& comment);
void writeRtkSensorYaml(const std::string& path, const RtkCalibration& calib,
                        const std::string& comment);

}  // namespace hvio
