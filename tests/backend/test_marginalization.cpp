// Schur-complement marginalization on a linear least-squares problem, where it is exact: the
// kept blocks minimizing [prior + the remaining residuals] equal those of the full problem, from
// any linearization point.
#include <gtest/gtest.h>

#include <random>

#include <ceres/problem.h>
#include <ceres/solver.h>

#include "backend/marginalization.h"

namespace hvio::backend {
namespace {

// r = sum_k A_k x_k - c over vector blocks.
class LinearCost : public ceres::CostFunction {
 public:
  LinearCost(std::vector<Eigen::MatrixXd> A, Eigen::VectorXd c)
      : A_(std::move(A)), c_(std::move(c)) {
    set_num_residuals(static_cast<int>(c_.size()));
    for (const auto& a : A_) mutable_parameter_block_sizes()->push_back(static_cast<int>(a.cols()));
  }
  bool Evaluate(double const* const* x, double* residuals, double** jacobians) const override {
    Eigen::Map<Eigen::VectorXd> r(residuals, c_.size());
    r = -c_;
    for (size_t k = 0; k < A_.size(); ++k) {
      r += A_[k] * Eigen::Map<const Eigen::VectorXd>(x[k], A_[k].cols());
      if (jacobians && jacobians[k]) {
        Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
            jacobians[k], A_[k].rows(), A_[k].cols()) = A_[k];
      }
    }
    return true;
  }

 private:
  std::vector<Eigen::MatrixXd> A_;
  Eigen::VectorXd c_;
};

struct Problem {
  std::mt19937 rng{7};
  std::normal_distribution<double> n{0.0, 1.0};
  Eigen::MatrixXd random(int r, int c) {
    Eigen::MatrixXd m(r, c);
    for (int i = 0; i < r; ++i) {
      for (int j = 0; j < c; ++j) m(i, j) = n(rng);
    }
    return m;
  }
  // Blocks x (dropped), y, z (kept); residuals 0, 1 touch x, 2, 3 do not.
  std::vector<std::unique_ptr<LinearCost>> costs() {
    std::vector<std::unique_ptr<LinearCost>> out;
    out.push_back(std::make_unique<LinearCost>(std::vector{random(3, 3)}, random(3, 1)));
    out.push_back(
        std::make_unique<LinearCost>(std::vector{random(4, 3), random(4, 2)}, random(4, 1)));
    out.push_back(
        std::make_unique<LinearCost>(std::vector{random(3, 2), random(3, 1)}, random(3, 1)));
    out.push_back(std::make_unique<LinearCost>(std::vector{random(2, 1)}, random(2, 1)));
    return out;
  }
};

void solve(ceres::Problem* problem) {
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.function_tolerance = 1e-16;
  options.gradient_tolerance = 1e-16;
  options.parameter_tolerance = 1e-16;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, problem, &summary);
}

TEST(Marginalization, SchurPriorGivesTheFullSolution) {
  Problem gen;
  auto full_costs = gen.costs();
  gen.rng.seed(7);
  auto marg_costs = gen.costs();

  double x[3] = {0, 0, 0};
  double y[2] = {0, 0};
  double z[1] = {0};
  {
    ceres::Problem::Options o;
    o.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem full(o);
    full.AddResidualBlock(full_costs[0].get(), nullptr, x);
    full.AddResidualBlock(full_costs[1].get(), nullptr, x, y);
    full.AddResidualBlock(full_costs[2].get(), nullptr, y, z);
    full.AddResidualBlock(full_costs[3].get(), nullptr, z);
    solve(&full);
  }
  const Eigen::Vector2d y_full(y[0], y[1]);
  const double z_full = z[0];

  // Linearize somewhere else: the prior of a linear problem must not depend on where.
  double x2[3] = {0.3, -1.0, 2.0};
  double y2[2] = {-0.5, 0.7};
  double z2[1] = {1.5};
  MarginalizationBuilder builder;
  builder.addBlock({x2, false, 3}, MarginalizationBuilder::Role::kDrop);
  builder.addBlock({y2, false, 2}, MarginalizationBuilder::Role::kKeep);
  builder.addBlock({z2, false, 1}, MarginalizationBuilder::Role::kKeep);
  builder.addResidual(std::move(marg_costs[0]), nullptr, {x2});
  builder.addResidual(std::move(marg_costs[1]), nullptr, {x2, y2});
  const auto prior = builder.marginalize();
  ASSERT_TRUE(prior);
  ASSERT_EQ(prior->blocks.size(), 1u);  // y only: z is touched by no marginalized residual
  EXPECT_EQ(prior->blocks[0].data, y2);

  ceres::Problem::Options o;
  o.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem reduced(o);
  MarginalizationFactor factor(prior);
  reduced.AddResidualBlock(&factor, nullptr, factor.parameterBlocks());
  reduced.AddResidualBlock(marg_costs[2].get(), nullptr, y2, z2);
  reduced.AddResidualBlock(marg_costs[3].get(), nullptr, z2);
  solve(&reduced);
  // Both are exact linear solves (condition numbers ~10 for these Gaussian matrices): only
  // round-off separates them.
  EXPECT_LT((Eigen::Vector2d(y2[0], y2[1]) - y_full).norm(), 1e-8);
  EXPECT_NEAR(z2[0], z_full, 1e-8);
}

// A block held constant in the solve (the gauge) stays constant through the marginalization:
// the prior then equals the full problem with that block fixed.
TEST(Marginalization, ConstantBlocksPassTheirInformationOn) {
  Problem gen;
  auto full_costs = gen.costs();
  gen.rng.seed(7);
  auto marg_costs = gen.costs();
  double x[3] = {0.2, -0.4, 0.9};  // held
  double y[2] = {0, 0};
  double z[1] = {0};
  {
    ceres::Problem::Options o;
    o.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem full(o);
    full.AddResidualBlock(full_costs[1].get(), nullptr, x, y);
    full.AddResidualBlock(full_costs[2].get(), nullptr, y, z);
    full.AddResidualBlock(full_costs[3].get(), nullptr, z);
    full.SetParameterBlockConstant(x);
    solve(&full);
  }
  const double z_full = z[0];
  double x2[3] = {0.2, -0.4, 0.9};
  double y2[2] = {1.0, -2.0};
  double z2[1] = {0.5};
  MarginalizationBuilder builder;
  builder.addBlock({x2, false, 3}, MarginalizationBuilder::Role::kConstant);
  builder.addBlock({y2, false, 2}, MarginalizationBuilder::Role::kDrop);
  builder.addBlock({z2, false, 1}, MarginalizationBuilder::Role::kKeep);
  builder.addResidual(std::move(marg_costs[1]), nullptr, {x2, y2});
  builder.addResidual(std::move(marg_costs[2]), nullptr, {y2, z2});
  const auto prior = builder.marginalize();
  ASSERT_TRUE(prior);
  ASSERT_EQ(prior->blocks.size(), 1u);
  ceres::Problem::Options o;
  o.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem reduced(o);
  MarginalizationFactor factor(prior);
  reduced.AddResidualBlock(&factor, nullptr, factor.parameterBlocks());
  reduced.AddResidualBlock(marg_costs[3].get(), nullptr, z2);
  solve(&reduced);
  EXPECT_NEAR(z2[0], z_full, 1e-8);  // exact linear solves, as above
}

TEST(Marginalization, RejectsUndeclaredOrRepeatedBlocks) {
  MarginalizationBuilder builder;
  double a[2] = {0, 0};
  double b[2] = {0, 0};
  builder.addBlock({a, false, 2}, MarginalizationBuilder::Role::kDrop);
  EXPECT_THROW(builder.addBlock({a, false, 2}, MarginalizationBuilder::Role::kKeep),
               std::invalid_argument);
  EXPECT_THROW(
      builder.addResidual(std::make_unique<LinearCost>(
                              std::vector<Eigen::MatrixXd>{Eigen::MatrixXd::Identity(2, 2)},
                              Eigen::VectorXd::Zero(2)),
                          nullptr, {b}),
      std::invalid_argument);
  // Only dropped blocks touched: nothing is left to hold a prior.
  builder.addResidual(
      std::make_unique<LinearCost>(std::vector<Eigen::MatrixXd>{Eigen::MatrixXd::Identity(2, 2)},
                                   Eigen::VectorXd::Zero(2)),
      nullptr, {a});
  EXPECT_EQ(builder.marginalize(), nullptr);
}

}  // namespace
}  // namespace hvio::backend
