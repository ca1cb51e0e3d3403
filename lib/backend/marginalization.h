// Schur-complement marginalization into a linear prior (the idea of VINS-Fusion's
// MarginalizationInfo): the residual blocks touching the states to drop are linearized at the
// current estimate, their Gauss-Newton system H dx = -g over [dropped, kept] is reduced to the kept
// blocks by the Schur complement, H* = H_kk - H_kd H_dd^-1 H_dk, g* = g_k - H_kd H_dd^-1 g_d, and
// factored as H* = J^T J, g* = J^T r. The prior's cost is 0.5 ||r + J (x [-] x0)||^2 with x0 the
// kept blocks' values at marginalization (their first estimate, never relinearized).
#pragma once

#include <memory>
#include <vector>

#include <ceres/cost_function.h>
#include <ceres/loss_function.h>
#include <Eigen/Core>

namespace hvio::backend {

// A parameter block: a plain vector, or a pose [p, q xyzw] on imu::PoseManifold (tangent 6).
struct PriorBlock {
  double* data = nullptr;
  bool is_pose = false;
  int size = 0;  // ambient size
  int tangentSize() const { return is_pose ? 6 : size; }
};

struct MarginalizationPrior {
  std::vector<PriorBlock> blocks;   // the kept blocks the prior constrains
  std::vector<Eigen::VectorXd> x0;  // their linearization points
  Eigen::MatrixXd J;                // rank x (sum of tangent sizes)
  Eigen::VectorXd r;                // rank
};

// Tangent difference x [-] x0 of a block (the pose manifold's Minus).
Eigen::VectorXd blockMinus(const PriorBlock& block, const double* x, const Eigen::VectorXd& x0);

class MarginalizationBuilder {
 public:
  enum class Role { kKeep, kDrop, kConstant };
  // Declares a parameter block: kept in the prior, marginalized out, or held constant (as the
  // gauge block of a solve: its Jacobian columns are left out, so the information it carried
  // passes into the prior instead of the gradient a constant block accumulates).
  void addBlock(const PriorBlock& block, Role role);
  // A residual block to linearize; its parameter blocks must have been declared. The loss, if
  // any, is applied as in iteratively reweighted least squares (residual and Jacobian scaled by
  // sqrt(rho'(s)) at the current estimate).
  void addResidual(std::unique_ptr<ceres::CostFunction> cost,
                   std::unique_ptr<ceres::LossFunction> loss, std::vector<double*> blocks);
  // The prior on the kept blocks touched by the residuals; null when none are kept.
  std::shared_ptr<const MarginalizationPrior> marginalize() const;

 private:
  struct Block {
    PriorBlock block;
    Role role = Role::kKeep;
  };
  struct Residual {
    std::unique_ptr<ceres::CostFunction> cost;
    std::unique_ptr<ceres::LossFunction> loss;
    std::vector<double*> blocks;
  };
  int indexOf(const double* data) const;

  std::vector<Block> blocks_;
  std::vector<Residual> residuals_;
};

// The prior as a Ceres cost function over prior.blocks (in that order).
class MarginalizationFactor : public ceres::CostFunction {
 public:
  explicit MarginalizationFactor(std::shared_ptr<const MarginalizationPrior> prior);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;
  std::vector<double*> parameterBlocks() const;

 private:
  std::shared_ptr<const MarginalizationPrior> prior_;
};

}  // namespace hvio::backend
