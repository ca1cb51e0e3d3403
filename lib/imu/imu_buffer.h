// The IMU samples of the recent past, in time order, for pre-integrating between any two frame
// times: the initializer and the sliding window pre-integrate between their frames, and re-do it
// when a frame leaves the window or the bias estimate moves.
#pragma once

#include <cstdint>
#include <deque>
#include <vector>

#include "core/calibration.h"
#include "core/measurements.h"
#include "imu/preintegration.h"

namespace hvio::imu {

class ImuBuffer {
 public:
  // Appends a sample; throws std::invalid_argument unless it is later than the last one.
  void add(const ImuSample& sample);

  bool empty() const { return samples_.empty(); }
  int64_t firstTimeNs() const { return samples_.front().t_ns; }
  int64_t lastTimeNs() const { return samples_.back().t_ns; }
  // True when [t0_ns, t1_ns] lies within the buffered samples.
  bool covers(int64_t t0_ns, int64_t t1_ns) const;

  // The sample at t_ns, interpolated between its neighbours. Requires covers(t_ns, t_ns).
  ImuSample at(int64_t t_ns) const;

  // Pre-integration from t0_ns to t1_ns (t0_ns < t1_ns, covers(t0_ns, t1_ns)) at `bias`, the end
  // samples interpolated at t0_ns and t1_ns. Throws std::invalid_argument otherwise.
  Preintegration integrate(int64_t t0_ns, int64_t t1_ns, const ImuBias& bias,
                           const ImuCalibration& noise) const;

  // Mean raw angular rate over [t0_ns, t1_ns] (t0_ns < t1_ns, covered): the rotation vector of
  // the integrated rotation divided by the time, bias not removed. This is the rotation a
  // quantity measured over the interval sees (an image displacement between two frames), free of
  // the rotor vibration that the rate at one instant carries.
  Vec3 meanRateRadps(int64_t t0_ns, int64_t t1_ns) const;

  // Forgets the samples no longer needed for times >= t_ns (keeps the one at or before it).
  void dropBefore(int64_t t_ns);

 private:
  // The samples from t0_ns to t1_ns, the ends interpolated; throws std::invalid_argument unless
  // t0_ns < t1_ns and covers(t0_ns, t1_ns).
  std::vector<ImuSample> between(int64_t t0_ns, int64_t t1_ns) const;
  // Index of the last sample at or before t_ns.
  size_t indexAtOrBefore(int64_t t_ns) const;

  std::deque<ImuSample> samples_;
};

}  // namespace hvio::imu
