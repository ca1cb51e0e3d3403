// The two initialization methods behind initialize() (initializer.h), on a validated window,
// and the steps they share.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "init/initializer.h"

namespace hvio::init {

// Paper III.B-E: homography chain, PnP scale, gyroscope bias, motion-field velocities.
InitResult initializeHomography(const InitParams& params, const std::vector<WindowFrame>& window,
                                const Calibration& calibration, const Vec3& g_w);

// VINS-Fusion's stereo initialization: PnP chain on stereo-triangulated points, gyroscope bias,
// IMU-propagated velocities.
InitResult initializePnp(const InitParams& params, const std::vector<WindowFrame>& window,
                         const Calibration& calibration);

// The PnP chain's camera poses T_w_c of every keyframe (the first at its IMU-only pose), or
// nullopt with *failure set.
std::optional<std::vector<SE3>> pnpCameraPoses(const InitParams& params,
                                               const std::vector<WindowFrame>& window,
                                               const Calibration& calibration,
                                               std::string* failure);

// Body poses T_w_b = T_w_c T_b_c^-1 of the camera poses.
std::vector<SE3> bodyPoses(const std::vector<SE3>& T_w_c, const SE3& T_b_c);

// Gyroscope bias by params.gyro_bias: the visual attitudes' (gyro_bias.h), the IMU-only phase's
// (window.front()'s) or the two fused.
Vec3 gyroBiasOfPoses(const InitParams& params, const std::vector<SE3>& T_w_b,
                     const std::vector<WindowFrame>& window);

// The gyro's body rotation q_bi_bj from keyframe i to the next one j (j.imu_from_previous),
// corrected to keyframe i's gyro bias (the IMU-only phase's).
Quat gyroDelta(const WindowFrame& i, const WindowFrame& j);

// Success: one state per frame at T_w_b and v_w_b with the calibrated gyroscope bias; the
// accelerometer bias stays the state's (the back end estimates it). Also one result->pairs entry
// per keyframe pair (kept if the method filled them) with its rotation_to_gyro_deg.
void setStates(const std::vector<WindowFrame>& window, const std::vector<SE3>& T_w_b,
               const std::vector<Vec3>& v_w_b, const Vec3& bias_gyro, InitResult* result);

}  // namespace hvio::init
