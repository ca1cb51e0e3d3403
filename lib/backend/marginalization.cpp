#include "backend/marginalization.h"

#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "core/lie.h"
#include "imu/pose_manifold.h"

namespace hvio::backend {

namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Eigenvalues below this (relative to the largest) are treated as zero: the unobservable
// directions (gauge) and numerical noise must not become infinite-information priors.
constexpr double kRelativeEigenFloor = 1e-10;

// d (ambient) / d (tangent) at x.
Eigen::MatrixXd plusJacobian(const PriorBlock& block, const double* x) {
  if (!block.is_pose) return Eigen::MatrixXd::Identity(block.size, block.size);
  RowMatrix J(imu::kPoseSize, 6);
  imu::PoseManifold().PlusJacobian(x, J.data());
  return J;
}

// Symmetric pseudo-inverse square root parts: returns V, S with small eigenvalues removed.
void positiveEigen(const Eigen::MatrixXd& A, Eigen::MatrixXd* V, Eigen::VectorXd* S) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (A + A.transpose()));
  const double floor = kRelativeEigenFloor * std::max(eig.eigenvalues().maxCoeff(), 0.0);
  int kept = 0;
  for (int i = 0; i < A.rows(); ++i) kept += eig.eigenvalues()[i] > floor ? 1 : 0;
  V->resize(A.rows(), kept);
  S->resize(kept);
  int k = 0;
  for (int i = 0; i < A.rows(); ++i) {
    if (!(eig.eigenvalues()[i] > floor)) continue;
    V->col(k) = eig.eigenvectors().col(i);
    (*S)[k] = eig.eigenvalues()[i];
    ++k;
  }
}

}  // namespace

Eigen::VectorXd blockMinus(const PriorBlock& block, const double* x, const Eigen::VectorXd& x0) {
  Eigen::VectorXd d(block.tangentSize());
  if (block.is_pose) {
    imu::PoseManifold().Minus(x, x0.data(), d.data());
  } else {
    d = Eigen::Map<const Eigen::VectorXd>(x, block.size) - x0;
  }
  return d;
}

void MarginalizationBuilder::addBlock(const PriorBlock& block, Role role) {
  if (indexOf(block.data) >= 0) throw std::invalid_argument("parameter block declared twice");
  blocks_.push_back({block, role});
}

void MarginalizationBuilder::addResidual(std::unique_ptr<ceres::CostFunction> cost,
                                         std::unique_ptr<ceres::LossFunction> loss,
                                         std::vector<double*> blocks) {
  for (const double* b : blocks) {
    if (indexOf(b) < 0) throw std::invalid_argument("residual on an undeclared block");
  }
  residuals_.push_back({std::move(cost), std::move(loss), std::move(blocks)});
}

int MarginalizationBuilder::indexOf(const double* data) const {
  for (size_t i = 0; i < blocks_.size(); ++i) {
    if (blocks_[i].block.data == data) return static_cast<int>(i);
  }
  return -1;
}

std::shared_ptr<const MarginalizationPrior> MarginalizationBuilder::marginalize() const {
  // Order: dropped blocks first, then the kept ones that some residual touches.
  std::vector<bool> used(blocks_.size(), false);
  for (const Residual& res : residuals_) {
    for (const double* b : res.blocks) used[indexOf(b)] = true;
  }
  std::vector<int> offset(blocks_.size(), -1);
  int m = 0;
  for (size_t i = 0; i < blocks_.size(); ++i) {
    if (blocks_[i].role == Role::kDrop && used[i]) {
      offset[i] = m;
      m += blocks_[i].block.tangentSize();
    }
  }
  int n = 0;
  auto prior = std::make_shared<MarginalizationPrior>();
  for (size_t i = 0; i < blocks_.size(); ++i) {
    if (blocks_[i].role != Role::kKeep || !used[i]) continue;
    const PriorBlock& b = blocks_[i].block;
    offset[i] = m + n;
    n += b.tangentSize();
    prior->blocks.push_back(b);
    prior->x0.push_back(Eigen::Map<const Eigen::VectorXd>(b.data, b.size));
  }
  if (n == 0) return nullptr;

  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(m + n, m + n);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(m + n);
  for (const Residual& res : residuals_) {
    const int dim = res.cost->num_residuals();
    Eigen::VectorXd r(dim);
    std::vector<RowMatrix> J_ambient;
    std::vector<double*> J_ptrs;
    for (size_t k = 0; k < res.blocks.size(); ++k) {
      J_ambient.emplace_back(dim, res.cost->parameter_block_sizes()[k]);
      J_ptrs.push_back(J_ambient.back().data());
    }
    if (!res.cost->Evaluate(res.blocks.data(), r.data(), J_ptrs.data())) {
      throw std::runtime_error("a residual failed to evaluate during marginalization");
    }
    double scale = 1.0;
    if (res.loss) {
      double rho[3];
      res.loss->Evaluate(r.squaredNorm(), rho);
      scale = std::sqrt(std::max(rho[1], 0.0));
    }
    r *= scale;
    std::vector<Eigen::MatrixXd> J_tangent;
    for (size_t k = 0; k < res.blocks.size(); ++k) {
      const PriorBlock& b = blocks_[indexOf(res.blocks[k])].block;
      J_tangent.push_back(scale * J_ambient[k] * plusJacobian(b, res.blocks[k]));
    }
    for (size_t a = 0; a < res.blocks.size(); ++a) {
      const int ia = offset[indexOf(res.blocks[a])];
      if (ia < 0) continue;  // a constant block
      const int na = static_cast<int>(J_tangent[a].cols());
      g.segment(ia, na) += J_tangent[a].transpose() * r;
      for (size_t c = 0; c < res.blocks.size(); ++c) {
        const int ic = offset[indexOf(res.blocks[c])];
        if (ic < 0) continue;
        H.block(ia, ic, na, J_tangent[c].cols()) += J_tangent[a].transpose() * J_tangent[c];
      }
    }
  }

  Eigen::MatrixXd H_star = H.bottomRightCorner(n, n);
  Eigen::VectorXd g_star = g.tail(n);
  if (m > 0) {
    Eigen::MatrixXd V;
    Eigen::VectorXd S;
    positiveEigen(H.topLeftCorner(m, m), &V, &S);
    const Eigen::MatrixXd H_dd_inv = V * S.cwiseInverse().asDiagonal() * V.transpose();
    const Eigen::MatrixXd H_kd = H.bottomLeftCorner(n, m);
    H_star -= H_kd * H_dd_inv * H_kd.transpose();
    g_star -= H_kd * H_dd_inv * g.head(m);
  }
  Eigen::MatrixXd V;
  Eigen::VectorXd S;
  positiveEigen(H_star, &V, &S);
  prior->J = S.cwiseSqrt().asDiagonal() * V.transpose();
  prior->r = S.cwiseSqrt().cwiseInverse().asDiagonal() * V.transpose() * g_star;
  return prior;
}

MarginalizationFactor::MarginalizationFactor(std::shared_ptr<const MarginalizationPrior> prior)
    : prior_(std::move(prior)) {
  set_num_residuals(static_cast<int>(prior_->r.size()));
  for (const PriorBlock& b : prior_->blocks) mutable_parameter_block_sizes()->push_back(b.size);
}

std::vector<double*> MarginalizationFactor::parameterBlocks() const {
  std::vector<double*> out;
  for (const PriorBlock& b : prior_->blocks) out.push_back(b.data);
  return out;
}

bool MarginalizationFactor::Evaluate(double const* const* parameters, double* residuals,
                                     double** jacobians) const {
  const MarginalizationPrior& p = *prior_;
  Eigen::Map<Eigen::VectorXd> r(residuals, p.r.size());
  r = p.r;
  int col = 0;
  for (size_t k = 0; k < p.blocks.size(); ++k) {
    const PriorBlock& b = p.blocks[k];
    const int nt = b.tangentSize();
    const Eigen::VectorXd dx = blockMinus(b, parameters[k], p.x0[k]);
    r += p.J.middleCols(col, nt) * dx;
    if (jacobians && jacobians[k]) {
      Eigen::Map<RowMatrix> Jk(jacobians[k], p.r.size(), b.size);
      if (b.is_pose) {
        // d dx / d ambient: the Minus of the pose manifold at x0, rotation part Jr^-1(dtheta).
        const Quat q(Eigen::Map<const Quat>(parameters[k] + 3));
        Jk.leftCols(3) = p.J.middleCols(col, 3);
        Jk.rightCols(4) = p.J.middleCols(col + 3, 3) * rightJacobianInvSO3(dx.tail<3>()) *
                          imu::quatMinusJacobian(q.normalized());
      } else {
        Jk = p.J.middleCols(col, nt);
      }
    }
    col += nt;
  }
  return true;
}

}  // namespace hvio::backend
