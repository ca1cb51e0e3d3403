// The estimator's state before visual-inertial initialization (paper Fig. 2, green): static
// alignment on the rest period at the start, then IMU-only dead reckoning. It answers "the state
// at frame time t" for every stereo frame; a state is ready once the IMU has reached t, so
// requests wait for the next sample (which is interpolated at t).
#pragma once

#include <deque>
#include <optional>
#include <vector>

#include "core/measurements.h"
#include "imu/propagation.h"
#include "imu/static_alignment.h"

namespace hvio::estimator {

class ImuOnlyPhase {
 public:
  explicit ImuOnlyPhase(const imu::ImuParams& params);

  void addImu(const ImuSample& sample);
  // Requests the state at t_ns (non-decreasing over calls).
  void requestState(int64_t t_ns);
  // End of data: aligns on what there is if the rest period was never completed, and answers the
  // remaining requests with the last state (no IMU beyond it). Returns how many requests were
  // answered that way.
  size_t finish();

  // The rig was found still at an answered state: dead reckoning goes on from position p_w_b at
  // zero velocity from the latest IMU sample, which is a sample past that state, or up to
  // imu.static_duration_s past it for the frames answered together after the static alignment
  // (whose states, answered before, keep their dead reckoning; the pipeline holds their rows).
  void holdStill(const Vec3& p_w_b);

  // States answered since the last call, in request order.
  std::vector<NavState> takeStates();
  const std::optional<imu::StaticAlignment>& alignment() const { return alignment_; }

 private:
  void startPropagation();
  // Answers the requests up to sample.t_ns, then propagates to it.
  void advance(const ImuSample& sample);
  void answer(NavState state, int64_t t_ns);

  imu::ImuParams params_;
  imu::StaticAligner aligner_;
  std::optional<imu::StaticAlignment> alignment_;
  std::optional<imu::ImuPropagator> propagator_;
  std::deque<int64_t> pending_t_ns_;
  std::vector<NavState> ready_;
};

}  // namespace hvio::estimator
