// Error statistics on associated, aligned trajectories: per-axis RMSE, maximum error, drift,
// Euler-angle errors in the paper's NED convention and the relative pose error over distance
// segments (KITTI / rpg_trajectory_evaluation).
#pragma once

#include <optional>
#include <vector>

#include "core/types.h"

namespace hvio::eval {

struct AxisRmse {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
  double norm = 0.0;  // sqrt(mean |e|^2): the ATE of evo / TUM
};

// Per-axis and norm RMSE; throws std::invalid_argument on an empty input.
AxisRmse rmse(const std::vector<Vec3>& errors);
Vec3 maxAbs(const std::vector<Vec3>& errors);
// Distance travelled up to each point along the polyline through the points (0 at the first).
std::vector<double> distanceAlong(const std::vector<Vec3>& points);

// Distance travelled up to each point of a noisy track (RTK), with the noise kept out: points
// are grouped in time order, and a point starts a new group when it is more than
// k sigma_m[i] sqrt(1 + 1/m) from the mean of the m points of the current group (the standard
// deviation of that difference for independent noise of norm sigma is sigma sqrt(1 + 1/m)). The
// distance is the polyline through the group means, the same for every point of a group: a
// track at rest is one group (distance 0), a moving one a chain of groups ~2 k sigma long.
std::vector<double> distanceAlongNoisy(const std::vector<Vec3>& points,
                                       const std::vector<double>& sigma_m, double k);

// Roll, pitch, yaw (deg) of R_n_b for a north-east-down world n: the z-y-x (yaw about down,
// pitch, roll) aerospace sequence, R_n_b = Rz(yaw) Ry(pitch) Rx(roll), as the paper reports.
Vec3 eulerNedDeg(const Mat3& R_n_b);
// est - ref per Euler angle, wrapped to (-180, 180].
Vec3 eulerErrorDeg(const Mat3& R_n_b_est, const Mat3& R_n_b_ref);

// One relative pose error result for a distance segment.
struct RpeSegment {
  double segment_m = 0.0;
  size_t pairs = 0;
  double trans_rmse_m = 0.0;
  std::optional<double> rot_rmse_deg;  // null without reference attitudes
};

// Poses of the body in one frame, one per associated timestamp.
struct PoseSeries {
  std::vector<Vec3> p;
  std::vector<Mat3> R;
};

// For every start i and segment length d, the first j whose distance along the reference
// (along_m, one per pose, non-decreasing) reaches along_m[i] + d; error E = (T_ref_i^-1 T_ref_j)^-1
// (T_est_i^-1 T_est_j), reporting RMSE of |trans(E)| and angle(E) (rpg_trajectory_evaluation's
// relative error). With has_ref_attitude = false the reference attitudes are the aligned estimate's
// own, so the translation error is |dp_est - dp_ref| and the rotation error is null. Segments with
// no pair are left out.
std::vector<RpeSegment> relativePoseError(const PoseSeries& ref, const PoseSeries& est,
                                          const std::vector<double>& along_m, bool has_ref_attitude,
                                          const std::vector<double>& segments_m);

// rpg_trajectory_evaluation's default segments: 10, 20, 30, 40, 50 % of the distance, rounded
// to 0.1 m, without duplicates or zero lengths.
std::vector<double> defaultRpeSegments(double distance_m);

}  // namespace hvio::eval
