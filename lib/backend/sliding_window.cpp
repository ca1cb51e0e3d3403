#include "backend/sliding_window.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <ceres/problem.h>
#include <ceres/solver.h>

#include "backend/pixel_deviation.h"
#include "backend/reprojection_factors.h"
#include "backend/zero_velocity_factor.h"
#include "core/lie.h"
#include "core/statistics.h"
#include "imu/imu_factor.h"

namespace hvio::backend {

namespace {

double focalPx(const CameraModel& model) { return 0.5 * (model.fu() + model.fv()); }

SE3 poseOf(const double* block) {
  return SE3(Eigen::Map<const Quat>(block + 3), Eigen::Map<const Vec3>(block));
}

}  // namespace

// One visual residual with what outlier rejection needs to find its observation again.
struct SlidingWindow::VisualResidual {
  std::unique_ptr<ceres::CostFunction> cost;
  std::unique_ptr<ceres::LossFunction> loss;
  std::vector<double*> blocks;
  double sigma_px = 0.0;
  int64_t id = 0;
  Frame* frame = nullptr;  // where the observation is
  bool right = false;      // the right camera's observation
  bool stereo = false;     // type 1 (anchor left -> anchor right)
};

SlidingWindow::SlidingWindow(const BackendParams& params,
                             const PixelDeviationParams& pixel_deviation,
                             const Calibration& calibration, const Vec3& g_w,
                             const imu::ImuParams& imu_params)
    : params_(params),
      pixel_deviation_(pixel_deviation),
      calibration_(calibration),
      g_w_(g_w),
      imu_params_(imu_params),
      f0_px_(focalPx(calibration.cam0.model)),
      f1_px_(focalPx(calibration.cam1.model)),
      T_c1_c0_(calibration.T_c0_c1().inverse()) {}

SlidingWindow::~SlidingWindow() = default;

std::unique_ptr<SlidingWindow::Frame> SlidingWindow::makeFrame(
    int64_t t_ns, const frontend::FrameFeatures& features, const NavState& state) {
  auto f = std::make_unique<Frame>();
  f->t_ns = t_ns;
  f->keyframe = features.stats.keyframe;
  Eigen::Map<Vec3>(f->pose) = state.p_w_b;
  Eigen::Map<Quat>(f->pose + 3) = state.q_w_b.normalized();
  Eigen::Map<Vec3>(f->speed_bias) = state.v_w_b;
  Eigen::Map<Vec3>(f->speed_bias + 3) = state.bias_gyro_radps;
  Eigen::Map<Vec3>(f->speed_bias + 6) = state.bias_accel_mps2;
  for (const frontend::FeatureObservation& o : features.features) {
    Observation obs;
    obs.xy = o.xy;
    if (o.right) obs.xy_right = o.right->xy;
    f->observations[o.id] = obs;
  }
  return f;
}

NavState SlidingWindow::stateOf(const Frame& frame) const {
  NavState s;
  s.t_ns = frame.t_ns;
  s.p_w_b = Eigen::Map<const Vec3>(frame.pose);
  s.q_w_b = Eigen::Map<const Quat>(frame.pose + 3).normalized();
  s.v_w_b = Eigen::Map<const Vec3>(frame.speed_bias);
  s.bias_gyro_radps = Eigen::Map<const Vec3>(frame.speed_bias + 3);
  s.bias_accel_mps2 = Eigen::Map<const Vec3>(frame.speed_bias + 6);
  return s;
}

void SlidingWindow::initialize(std::vector<init::WindowFrame> keyframes) {
  if (keyframes.size() < 2) throw std::invalid_argument("the window needs at least 2 keyframes");
  frames_.clear();
  tracks_.clear();
  rejected_ids_.clear();
  prior_.reset();
  for (size_t k = 0; k < keyframes.size(); ++k) {
    init::WindowFrame& w = keyframes[k];
    if (k > 0 && w.t_ns <= keyframes[k - 1].t_ns) {
      throw std::invalid_argument("window keyframes out of time order");
    }
    if (k > 0 && !w.imu_from_previous) {
      throw std::invalid_argument("window keyframe without the IMU from the previous one");
    }
    auto f = makeFrame(w.t_ns, w.features, w.state);
    f->keyframe = true;  // the initializer's window holds keyframes only
    f->still = w.still;
    if (k > 0) f->imu_from_previous = std::move(w.imu_from_previous);
    frames_.push_back(std::move(f));
    registerTracks(*frames_.back());
  }
  triangulate();
  std::copy(frames_.front()->pose, frames_.front()->pose + imu::kPoseSize, gauge_pose_);
  std::copy(frames_.front()->speed_bias, frames_.front()->speed_bias + imu::kSpeedBiasSize,
            prior_speed_bias_);
  last_solve_ = SolveStats();
}

ceres::CostFunction* SlidingWindow::gaugeFactor() const {
  return GaugeResidual::create(gauge_pose_, params_.gauge_sigma_m, params_.gauge_sigma_rad);
}

ceres::CostFunction* SlidingWindow::biasPriorFactor() const {
  return BiasPriorResidual::create(prior_speed_bias_, params_.prior_gyro_bias_radps,
                                   params_.prior_accel_bias_mps2);
}

int64_t SlidingWindow::oldestTimeNs() const {
  if (frames_.empty()) throw std::logic_error("the sliding window is not initialized");
  return frames_.front()->t_ns;
}

std::vector<NavState> SlidingWindow::states() const {
  std::vector<NavState> out;
  for (const auto& f : frames_) out.push_back(stateOf(*f));
  return out;
}

void SlidingWindow::dropRejected(Frame& frame) {
  for (auto it = rejected_ids_.begin(); it != rejected_ids_.end();) {
    if (frame.observations.erase(*it)) {
      ++it;
    } else {
      it = rejected_ids_.erase(it);  // the track ended: its id does not come back
    }
  }
}

void SlidingWindow::removeFeature(int64_t id) {
  tracks_.erase(id);
  for (auto& f : frames_) f->observations.erase(id);
  rejected_ids_.insert(id);
}

void SlidingWindow::registerTracks(Frame& frame) {
  for (const auto& entry : frame.observations) {
    tracks_.try_emplace(entry.first, Track{&frame, 0.0, false});
  }
}

void SlidingWindow::removeFrame(size_t index) {
  const Frame* gone = frames_[index].get();
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    Track& t = it->second;
    if (t.anchor != gone) {
      ++it;
      continue;
    }
    Frame* next = nullptr;
    for (size_t k = index + 1; k < frames_.size() && !next; ++k) {
      if (frames_[k]->observations.count(it->first)) next = frames_[k].get();
    }
    if (!next) {
      it = tracks_.erase(it);
      continue;
    }
    if (t.has_depth) {
      // Move the point from the old anchor's left camera into the new one's.
      const SE3 T_w_c_old = poseOf(gone->pose) * calibration_.cam0.T_b_c;
      const SE3 T_c_new_w = (poseOf(next->pose) * calibration_.cam0.T_b_c).inverse();
      const Vec2& xy = gone->observations.at(it->first).xy;
      const Vec3 p_c = T_c_new_w * (T_w_c_old * (Vec3(xy.x(), xy.y(), 1.0) / t.inverse_depth));
      t.has_depth = p_c.z() > params_.min_depth_m && p_c.z() < params_.max_depth_m;
      t.inverse_depth = 1.0 / p_c.z();
    }
    t.anchor = next;
    ++it;
  }
  frames_.erase(frames_.begin() + static_cast<std::ptrdiff_t>(index));
}

namespace {

Vec3 bearingOf(const Vec2& xy) { return Vec3(xy.x(), xy.y(), 1.0); }

imu::ImuBias biasOf(const double* speed_bias) {
  imu::ImuBias b;
  b.gyro_radps = Eigen::Map<const Vec3>(speed_bias + 3);
  b.accel_mps2 = Eigen::Map<const Vec3>(speed_bias + 6);
  return b;
}

}  // namespace

std::optional<double> SlidingWindow::triangulateTwoView(int64_t id, const Track& track,
                                                        Frame** last_frame) const {
  Frame* last = nullptr;
  for (const auto& f : frames_) {
    if (f.get() != track.anchor && f->observations.count(id)) last = f.get();
  }
  *last_frame = last;
  if (!last) return std::nullopt;
  const SE3 T_ci_cj = (poseOf(track.anchor->pose) * calibration_.cam0.T_b_c).inverse() *
                      poseOf(last->pose) * calibration_.cam0.T_b_c;
  const Vec3 b_i = bearingOf(track.anchor->observations.at(id).xy);
  const Vec3 d_j = T_ci_cj.rotation() * bearingOf(last->observations.at(id).xy);
  const double cos_angle = b_i.dot(d_j) / (b_i.norm() * d_j.norm());
  if (cos_angle > std::cos(params_.min_triangulation_angle_deg * EIGEN_PI / 180.0)) {
    return std::nullopt;
  }
  // Closest points of the rays s b_i and o + u d_j (the midpoint method), s is the depth.
  Eigen::Matrix<double, 3, 2> A;
  A << b_i, -d_j;
  const Vec2 su = A.colPivHouseholderQr().solve(T_ci_cj.translation());
  return su[0];
}

void SlidingWindow::triangulate() {
  for (auto& [id, t] : tracks_) {
    if (t.has_depth) continue;
    const Observation& o = t.anchor->observations.at(id);
    std::optional<double> z;
    if (o.xy_right) {
      if (const auto st = triangulateStereo(o.xy, *o.xy_right, T_c1_c0_, f1_px_)) {
        z = st->depth_m;
      }
    }
    Frame* partner = nullptr;
    if (!z) z = triangulateTwoView(id, t, &partner);
    if (z && *z > params_.min_depth_m && *z < params_.max_depth_m) {
      t.inverse_depth = 1.0 / *z;
      t.has_depth = true;
      if (partner) partner->observations.at(id).fixes_depth = true;
    }
  }
}

bool SlidingWindow::eligible(int64_t id, const Track& track) const {
  if (!track.has_depth) return false;
  int seen = 0;
  for (const auto& f : frames_) seen += f->observations.count(id) ? 1 : 0;
  return seen >= params_.min_track_frames;
}

Vec3 SlidingWindow::meanRateRadps(size_t from, size_t to) const {
  Quat q_from_to = Quat::Identity();
  for (size_t k = from + 1; k <= to; ++k) {
    const imu::Preintegration& pre = *frames_[k]->imu_from_previous;
    q_from_to = q_from_to * pre.corrected(biasOf(frames_[k - 1]->speed_bias)).q_i_j;
  }
  const double dt_s = 1e-9 * static_cast<double>(frames_[to]->t_ns - frames_[from]->t_ns);
  return logQuat(q_from_to) / dt_s;
}

void SlidingWindow::freezeModelDeviations() {
  const SE3& T_b_c0 = calibration_.cam0.T_b_c;
  const SE3& T_b_c1 = calibration_.cam1.T_b_c;
  const auto deviationPx = [&](const Vec3& p_w, const Frame& f, const SE3& T_b_c, const Vec2& xy,
                               double f_px) {
    const Vec3 p_c = (poseOf(f.pose) * T_b_c).inverse() * p_w;
    if (!(p_c.z() > 0.0)) return params_.max_sigma_px;
    return f_px * (p_c.head<2>() / p_c.z() - xy).norm();
  };
  for (auto& [id, t] : tracks_) {
    if (!eligible(id, t)) continue;
    const Vec3 p_w = poseOf(t.anchor->pose) * T_b_c0 *
                     (bearingOf(t.anchor->observations.at(id).xy) / t.inverse_depth);
    for (auto& f : frames_) {
      if (f.get() == t.anchor) continue;
      const auto it = f->observations.find(id);
      if (it == f->observations.end()) continue;
      Observation& o = it->second;
      if (!o.model_px && !o.fixes_depth) o.model_px = deviationPx(p_w, *f, T_b_c0, o.xy, f0_px_);
      if (o.xy_right && !o.model_right_px) {
        o.model_right_px = deviationPx(p_w, *f, T_b_c1, *o.xy_right, f1_px_);
      }
    }
  }
}

std::unique_ptr<ceres::LossFunction> SlidingWindow::lossFor(double sigma_px) const {
  const double threshold = pixel_deviation_.mode == PixelDeviationMode::kPredicted
                               ? pixel_deviation_.huber_px / sigma_px
                               : params_.huber_sigmas;
  return std::make_unique<ceres::HuberLoss>(threshold);
}

std::pair<double, double> SlidingWindow::sigmas(int64_t id, const Track& track,
                                                const Frame* skip) const {
  if (pixel_deviation_.mode == PixelDeviationMode::kFixed) {
    return {pixel_deviation_.fixed_px, pixel_deviation_.fixed_px};
  }
  const Frame& a = *track.anchor;
  const Observation& o = a.observations.at(id);
  const bool predicted = pixel_deviation_.mode == PixelDeviationMode::kPredicted;
  // A measurement the model cannot explain at all (no stereo solution, no later observation)
  // gets the largest deviation.
  double sigma1 = params_.max_sigma_px;
  if (o.xy_right) {
    if (const auto st = triangulateStereo(o.xy, *o.xy_right, T_c1_c0_, f1_px_)) {
      sigma1 = st->sigma_px;  // eq. 15-17
      if (predicted) sigma1 = std::hypot(sigma1, pixel_deviation_.tracker_px);
    }
  }
  const auto anchor_it =
      std::find_if(frames_.begin(), frames_.end(), [&](const auto& f) { return f.get() == &a; });
  if (predicted) {
    std::vector<double> model_px;
    for (auto it = anchor_it + 1; it != frames_.end(); ++it) {
      if (it->get() == skip) continue;
      const auto next = (*it)->observations.find(id);
      if (next == (*it)->observations.end()) continue;
      if (next->second.model_px) model_px.push_back(*next->second.model_px);
      if (next->second.model_right_px) model_px.push_back(*next->second.model_right_px);
    }
    return {sigma1, pooledSigmaPx(model_px, pixel_deviation_.tracker_px)};
  }
  double sigma2 = params_.max_sigma_px;
  for (auto it = anchor_it + 1; it != frames_.end(); ++it) {
    if (it->get() == skip) continue;
    const auto next = (*it)->observations.find(id);
    if (next == (*it)->observations.end()) continue;
    // Eq. 18-20 from the anchor frame k to the next window frame that sees the feature, with the
    // current estimate of the anchor's state and the gyro's mean rate over that interval, the
    // one the prediction (eq. 19) spans.
    const NavState s = stateOf(a);
    const size_t from = static_cast<size_t>(anchor_it - frames_.begin());
    const size_t to = static_cast<size_t>(it - frames_.begin());
    const CameraMotion motion =
        cameraMotion(s.q_w_b, s.v_w_b, meanRateRadps(from, to), calibration_.cam0.T_b_c);
    const double dt_s = 1e-9 * static_cast<double>((*it)->t_ns - a.t_ns);
    sigma2 = motionFieldSigmaPx(bearingOf(o.xy) / track.inverse_depth, motion, next->second.xy,
                                dt_s, f0_px_);
    break;
  }
  const auto clamp = [&](double s) {
    return std::clamp(s, params_.min_sigma_px, params_.max_sigma_px);
  };
  return {clamp(sigma1), clamp(sigma2)};
}

std::vector<SlidingWindow::VisualResidual> SlidingWindow::visualResiduals(int64_t id, Track& track,
                                                                          const Frame* skip) const {
  // Named variables, not a structured binding: the lambda below captures them (C++17 clang).
  const std::pair<double, double> sigma = sigmas(id, track, skip);
  const double sigma1 = sigma.first;
  const double sigma2 = sigma.second;
  Frame& a = *track.anchor;
  const Observation& oa = a.observations.at(id);
  double* rho = &track.inverse_depth;
  std::vector<VisualResidual> out;
  if (oa.xy_right) {
    VisualResidual r;
    r.cost = std::make_unique<StereoAnchorFactor>(oa.xy, *oa.xy_right, T_c1_c0_, f1_px_ / sigma1);
    r.loss = lossFor(sigma1);
    r.blocks = {rho};
    r.sigma_px = sigma1;
    r.id = id;
    r.frame = &a;
    r.right = true;
    r.stereo = true;
    out.push_back(std::move(r));
  }
  const SE3& T_b_c0 = calibration_.cam0.T_b_c;
  for (const auto& f : frames_) {
    if (f.get() == &a || f.get() == skip) continue;
    const auto it = f->observations.find(id);
    if (it == f->observations.end()) continue;
    const auto add = [&](const Vec2& xy, const SE3& T_b_cj, double f_px, bool right) {
      VisualResidual r;
      r.cost = std::make_unique<TwoFrameFactor>(oa.xy, xy, T_b_c0, T_b_cj, f_px / sigma2);
      r.loss = lossFor(sigma2);
      r.blocks = {a.pose, f->pose, rho};
      r.sigma_px = sigma2;
      r.id = id;
      r.frame = f.get();
      r.right = right;
      out.push_back(std::move(r));
    };
    add(it->second.xy, T_b_c0, f0_px_, false);
    if (it->second.xy_right) add(*it->second.xy_right, calibration_.cam1.T_b_c, f1_px_, true);
  }
  return out;
}

std::unique_ptr<ceres::CostFunction> SlidingWindow::zeroVelocityFactor(const Frame& frame) {
  if (!frame.still) return nullptr;
  return std::unique_ptr<ceres::CostFunction>(
      ZeroVelocityResidual::create(frame.still->velocity_sigma_mps));
}

std::unique_ptr<ceres::CostFunction> SlidingWindow::positionHoldFactor(size_t k) const {
  const Frame& f = *frames_[k];
  if (!f.still || !f.still->since_previous || !frames_[k - 1]->still ||
      !(f.still->position_sigma_m > 0.0)) {
    return nullptr;
  }
  return std::unique_ptr<ceres::CostFunction>(
      PositionHoldResidual::create(f.still->position_sigma_m));
}

void SlidingWindow::optimize() {
  SolveStats stats;
  stats.frames = static_cast<int>(frames_.size());
  stats.has_prior = prior_ != nullptr;
  // Declared before the problem, which does not own them, so they outlive it.
  std::vector<std::unique_ptr<ceres::CostFunction>> owned;
  std::vector<VisualResidual> visual;
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  for (size_t k = 0; k < frames_.size(); ++k) {
    Frame& f = *frames_[k];
    problem.AddParameterBlock(f.pose, imu::kPoseSize, &pose_manifold_);
    problem.AddParameterBlock(f.speed_bias, imu::kSpeedBiasSize);
    if (auto factor = zeroVelocityFactor(f)) {
      problem.AddResidualBlock(factor.get(), nullptr, f.speed_bias);
      owned.push_back(std::move(factor));
    }
    if (k == 0) continue;
    Frame& prev = *frames_[k - 1];
    if (auto factor = positionHoldFactor(k)) {
      problem.AddResidualBlock(factor.get(), nullptr, prev.pose, f.pose);
      owned.push_back(std::move(factor));
    }
    owned.push_back(std::make_unique<imu::ImuFactor>(f.imu_from_previous.get(), g_w_));
    problem.AddResidualBlock(owned.back().get(), nullptr, prev.pose, prev.speed_bias, f.pose,
                             f.speed_bias);
  }
  if (prior_) {
    auto factor = std::make_unique<MarginalizationFactor>(prior_);
    problem.AddResidualBlock(factor.get(), nullptr, factor->parameterBlocks());
    owned.push_back(std::move(factor));
  } else {
    owned.emplace_back(gaugeFactor());
    problem.AddResidualBlock(owned.back().get(), nullptr, frames_.front()->pose);
    owned.emplace_back(biasPriorFactor());
    problem.AddResidualBlock(owned.back().get(), nullptr, frames_.front()->speed_bias);
  }
  if (pixel_deviation_.mode == PixelDeviationMode::kPredicted) freezeModelDeviations();
  std::vector<double> sigmas_px;
  std::vector<double> stereo_sigmas_px;
  std::vector<double> temporal_sigmas_px;
  for (auto& [id, t] : tracks_) {
    if (!eligible(id, t)) continue;
    ++stats.features;
    for (VisualResidual& r : visualResiduals(id, t)) {
      problem.AddResidualBlock(r.cost.get(), r.loss.get(), r.blocks);
      sigmas_px.push_back(r.sigma_px);
      (r.stereo ? stereo_sigmas_px : temporal_sigmas_px).push_back(r.sigma_px);
      ++(r.stereo ? stats.stereo_residuals : stats.temporal_residuals);
      visual.push_back(std::move(r));
    }
  }
  if (!sigmas_px.empty()) {
    stats.median_sigma_px = median(sigmas_px);
    stats.min_sigma_px = *std::min_element(sigmas_px.begin(), sigmas_px.end());
    stats.max_sigma_px = *std::max_element(sigmas_px.begin(), sigmas_px.end());
  }
  stats.median_stereo_sigma_px = median(stereo_sigmas_px);
  stats.p90_stereo_sigma_px = quantile(stereo_sigmas_px, 0.9);
  stats.median_temporal_sigma_px = median(temporal_sigmas_px);
  stats.p90_temporal_sigma_px = quantile(temporal_sigmas_px, 0.9);

  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_SCHUR;
  options.trust_region_strategy_type = ceres::DOGLEG;
  options.max_num_iterations = params_.max_iterations;
  options.num_threads = params_.num_threads;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  stats.iterations = summary.num_successful_steps + summary.num_unsuccessful_steps;
  stats.initial_cost = summary.initial_cost;
  stats.final_cost = summary.final_cost;
  stats.solution_usable = summary.IsSolutionUsable();
  for (auto& f : frames_) Eigen::Map<Quat>(f->pose + 3).normalize();

  std::map<int64_t, std::pair<double, int>> feature_error_px;  // sum, count
  std::vector<double> whitened;  // pixel error / sigma_px, per residual of `visual`
  for (const VisualResidual& r : visual) {
    Vec2 res;
    r.cost->Evaluate(r.blocks.data(), res.data(), nullptr);
    whitened.push_back(res.norm());
    auto& [sum, count] = feature_error_px[r.id];
    sum += res.norm() * r.sigma_px;
    ++count;
  }
  stats.median_whitened = median(whitened);
  stats.p90_whitened = quantile(whitened, 0.9);
  if (params_.feature_outlier_px > 0.0) {
    for (const auto& [id, error] : feature_error_px) {
      if (!(error.first / error.second <= params_.feature_outlier_px)) {
        removeFeature(id);
        ++stats.features_removed;
      }
    }
  }
  for (size_t k = 0; k < visual.size(); ++k) {
    const VisualResidual& r = visual[k];
    if (rejected_ids_.count(r.id)) continue;
    // In pixels, the same gate in both modes: in dynamic mode the deviation follows the
    // residual itself (eq. 17 is the stereo residual's epipolar part), so a gate in sigmas
    // would keep almost anything.
    if (!(whitened[k] * r.sigma_px <= params_.outlier_px)) {
      Frame& f = *r.frame;
      const auto it = f.observations.find(r.id);
      if (it == f.observations.end()) continue;
      ++stats.outliers_removed;
      if (r.right) {
        it->second.xy_right.reset();
        it->second.model_right_px.reset();
      } else {
        f.observations.erase(it);
      }
    }
  }
  for (auto& [id, t] : tracks_) {
    if (!t.has_depth) continue;
    const double z = 1.0 / t.inverse_depth;
    if (!(z > params_.min_depth_m && z < params_.max_depth_m)) t.has_depth = false;
  }
  last_solve_ = stats;
}

void SlidingWindow::repropagate() {
  for (size_t k = 1; k < frames_.size(); ++k) {
    auto& pre = frames_[k]->imu_from_previous;
    const imu::ImuBias bias = biasOf(frames_[k - 1]->speed_bias);
    if (!imu::needsRepropagation(*pre, bias, imu_params_)) continue;
    // A copy: the initializer's frames may share the pre-integration.
    pre = std::make_shared<imu::Preintegration>(*pre);
    pre->repropagate(bias);
  }
}

void SlidingWindow::marginalizeOldest() {
  using Role = MarginalizationBuilder::Role;
  MarginalizationBuilder builder;
  for (size_t k = 0; k < frames_.size(); ++k) {
    builder.addBlock({frames_[k]->pose, true, imu::kPoseSize}, k > 0 ? Role::kKeep : Role::kDrop);
    builder.addBlock({frames_[k]->speed_bias, false, imu::kSpeedBiasSize},
                     k == 0 ? Role::kDrop : Role::kKeep);
  }
  Frame& oldest = *frames_[0];
  Frame& second = *frames_[1];
  builder.addResidual(std::make_unique<imu::ImuFactor>(second.imu_from_previous.get(), g_w_),
                      nullptr, {oldest.pose, oldest.speed_bias, second.pose, second.speed_bias});
  if (auto factor = zeroVelocityFactor(oldest)) {
    builder.addResidual(std::move(factor), nullptr, {oldest.speed_bias});
  }
  if (auto factor = positionHoldFactor(1)) {
    builder.addResidual(std::move(factor), nullptr, {oldest.pose, second.pose});
  }
  if (prior_) {
    auto factor = std::make_unique<MarginalizationFactor>(prior_);
    std::vector<double*> blocks = factor->parameterBlocks();
    builder.addResidual(std::move(factor), nullptr, std::move(blocks));
  } else {
    // The gauge passes into the first prior.
    builder.addResidual(std::unique_ptr<ceres::CostFunction>(gaugeFactor()), nullptr,
                        {oldest.pose});
    builder.addResidual(std::unique_ptr<ceres::CostFunction>(biasPriorFactor()), nullptr,
                        {oldest.speed_bias});
  }
  // The newest frame leaves at the next slide if it is no keyframe: the prior must not hold it.
  const Frame* skip = frames_.back()->keyframe ? nullptr : frames_.back().get();
  for (auto& [id, t] : tracks_) {
    if (t.anchor != &oldest || !eligible(id, t)) continue;
    builder.addBlock({&t.inverse_depth, false, 1}, Role::kDrop);
    for (VisualResidual& r : visualResiduals(id, t, skip)) {
      builder.addResidual(std::move(r.cost), std::move(r.loss), std::move(r.blocks));
    }
  }
  prior_ = builder.marginalize();
  removeFrame(0);
  frames_.front()->imu_from_previous.reset();
}

void SlidingWindow::dropSecondNewest(const imu::ImuBuffer& imu) {
  const size_t n = frames_.size();
  const Frame& before = *frames_[n - 3];
  Frame& newest = *frames_[n - 1];
  // VINS-Fusion merges the dropped frame's IMU into the next interval; re-integrating from the
  // raw samples is the same.
  newest.imu_from_previous = std::make_shared<imu::Preintegration>(
      imu.integrate(before.t_ns, newest.t_ns, biasOf(before.speed_bias), calibration_.imu));
  // The newest is held to `before` only if the dropped frame between them was still too.
  const Frame& dropped = *frames_[n - 2];
  if (newest.still) {
    newest.still->since_previous =
        newest.still->since_previous && dropped.still && dropped.still->since_previous;
  }
  removeFrame(n - 2);
}

NavState SlidingWindow::addFrame(int64_t t_ns, const frontend::FrameFeatures& features,
                                 const imu::ImuBuffer& imu, std::optional<init::Stillness> still) {
  if (frames_.empty()) throw std::logic_error("the sliding window is not initialized");
  const Frame& last = *frames_.back();
  if (t_ns <= last.t_ns) throw std::invalid_argument("frame time not after the window's newest");
  auto pre = std::make_shared<imu::Preintegration>(
      imu.integrate(last.t_ns, t_ns, biasOf(last.speed_bias), calibration_.imu));
  auto frame = makeFrame(t_ns, features, imu::predictState(stateOf(last), *pre, g_w_));
  frame->imu_from_previous = std::move(pre);
  frame->still = still;
  dropRejected(*frame);
  frames_.push_back(std::move(frame));
  registerTracks(*frames_.back());
  triangulate();
  optimize();
  repropagate();
  const NavState out = stateOf(*frames_.back());
  if (!frames_[frames_.size() - 2]->keyframe) {
    dropSecondNewest(imu);
  } else if (static_cast<int>(frames_.size()) > params_.window_size) {
    marginalizeOldest();
  }
  return out;
}

}  // namespace hvio::backend
