#include "estimator/imu_only_phase.h"

#include <spdlog/spdlog.h>

namespace hvio::estimator {

ImuOnlyPhase::ImuOnlyPhase(const imu::ImuParams& params) : params_(params), aligner_(params) {}

void ImuOnlyPhase::addImu(const ImuSample& sample) {
  if (propagator_) {
    advance(sample);
  } else if (aligner_.add(sample)) {
    startPropagation();
  }
}

void ImuOnlyPhase::startPropagation() {
  alignment_ = aligner_.align();
  if (!alignment_->at_rest) {
    spdlog::warn(
        "static alignment: the first {:.2f} s are not at rest (gyro std {:.4f} rad/s, accel std "
        "{:.3f} m/s^2); roll, pitch and gyro bias may be wrong",
        params_.static_duration_s, alignment_->gyro_std_radps, alignment_->accel_std_mps2);
  }
  const std::vector<ImuSample>& samples = aligner_.samples();
  propagator_.emplace(alignment_->state, samples.front(), Vec3(0, 0, -params_.gravity_mps2));
  // Frames before the first IMU sample: the body was at rest there.
  while (!pending_t_ns_.empty() && pending_t_ns_.front() <= samples.front().t_ns) {
    answer(propagator_->state(), pending_t_ns_.front());
    pending_t_ns_.pop_front();
  }
  for (size_t k = 1; k < samples.size(); ++k) advance(samples[k]);
}

void ImuOnlyPhase::advance(const ImuSample& sample) {
  while (!pending_t_ns_.empty() && pending_t_ns_.front() <= sample.t_ns) {
    const int64_t t_ns = pending_t_ns_.front();
    pending_t_ns_.pop_front();
    imu::ImuPropagator at_t = *propagator_;
    if (t_ns > at_t.lastSample().t_ns) {
      at_t.propagate(imu::interpolateImu(at_t.lastSample(), sample, t_ns));
    }
    answer(at_t.state(), t_ns);
  }
  propagator_->propagate(sample);
}

void ImuOnlyPhase::requestState(int64_t t_ns) {
  if (propagator_ && t_ns <= propagator_->lastSample().t_ns) {
    answer(propagator_->state(), t_ns);
  } else {
    pending_t_ns_.push_back(t_ns);
  }
}

void ImuOnlyPhase::holdStill(const Vec3& p_w_b) {
  if (propagator_) propagator_->holdStill(p_w_b);
}

size_t ImuOnlyPhase::finish() {
  if (!propagator_ && !aligner_.samples().empty()) {
    spdlog::warn("static alignment on {} IMU samples only (less than {:.2f} s of data)",
                 aligner_.samples().size(), params_.static_duration_s);
    startPropagation();
  }
  const size_t held = propagator_ ? pending_t_ns_.size() : 0;
  while (propagator_ && !pending_t_ns_.empty()) {
    answer(propagator_->state(), pending_t_ns_.front());
    pending_t_ns_.pop_front();
  }
  return held;
}

void ImuOnlyPhase::answer(NavState state, int64_t t_ns) {
  state.t_ns = t_ns;
  ready_.push_back(state);
}

std::vector<NavState> ImuOnlyPhase::takeStates() {
  std::vector<NavState> out;
  out.swap(ready_);
  return out;
}

}  // namespace hvio::estimator
