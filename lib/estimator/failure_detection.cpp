#include "estimator/failure_detection.h"

namespace hvio::estimator {

namespace {

bool finite(const NavState& s) {
  return s.p_w_b.allFinite() && s.q_w_b.coeffs().allFinite() && s.v_w_b.allFinite() &&
         s.bias_gyro_radps.allFinite() && s.bias_accel_mps2.allFinite();
}

}  // namespace

FailureParams loadFailureParams(const ConfigSection& section) {
  FailureParams p;
  section.get("enabled", &p.enabled);
  section.get("min_tracked_features", &p.min_tracked_features, atLeast(0));
  section.get("max_accel_bias_mps2", &p.max_accel_bias_mps2, greaterThan(0.0));
  section.get("max_gyro_bias_radps", &p.max_gyro_bias_radps, greaterThan(0.0));
  section.get("max_position_jump_m", &p.max_position_jump_m, greaterThan(0.0));
  section.get("max_speed_mps", &p.max_speed_mps, greaterThan(0.0));
  section.get("lost_frames", &p.lost_frames, atLeast(0));
  section.getEnum<std::optional<init::InitMethod>>("reinit_method",
                                                   {{"pnp", init::InitMethod::kPnp},
                                                    {"homography", init::InitMethod::kHomography},
                                                    {"same", std::nullopt}},
                                                   &p.reinit_method);
  return p;
}

const char* failureReasonName(FailureReason reason) {
  switch (reason) {
    case FailureReason::kNonFinite:
      return "non_finite";
    case FailureReason::kAccelBias:
      return "accel_bias";
    case FailureReason::kGyroBias:
      return "gyro_bias";
    case FailureReason::kPositionJump:
      return "position_jump";
    case FailureReason::kSpeed:
      return "speed";
    case FailureReason::kLostFeatures:
      return "lost_features";
    case FailureReason::kSolveFailed:
      return "solve_failed";
  }
  return "unknown";
}

std::vector<FailureReason> FailureDetector::check(const NavState& previous, const NavState& current,
                                                  const backend::SolveStats& solve) {
  std::vector<FailureReason> reasons;
  lost_count_ = solve.features < params_.min_tracked_features ? lost_count_ + 1 : 0;
  if (!solve.solution_usable) reasons.push_back(FailureReason::kSolveFailed);
  if (!finite(current)) {
    reasons.push_back(FailureReason::kNonFinite);
  } else {
    if (current.bias_accel_mps2.norm() > params_.max_accel_bias_mps2) {
      reasons.push_back(FailureReason::kAccelBias);
    }
    if (current.bias_gyro_radps.norm() > params_.max_gyro_bias_radps) {
      reasons.push_back(FailureReason::kGyroBias);
    }
    if ((current.p_w_b - previous.p_w_b).norm() > params_.max_position_jump_m) {
      reasons.push_back(FailureReason::kPositionJump);
    }
    if (current.v_w_b.norm() > params_.max_speed_mps) reasons.push_back(FailureReason::kSpeed);
  }
  if (params_.lost_frames > 0 && lost_count_ >= params_.lost_frames) {
    reasons.push_back(FailureReason::kLostFeatures);
  }
  return reasons;
}

}  // namespace hvio::estimator
