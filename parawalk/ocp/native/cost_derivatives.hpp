// The derivatives of a Crocoddyl cost sum, with its Gauss-Newton Hessian in one product.
//
// crocoddyl::CostModelSum::calcDiff has every cost fill its own Hessian, nx x nx (Eigen zeroes
// it, then adds the product R^T diag(Arr) R, whose inner dimension is the residual's few rows),
// and then adds the costs' Hessians up, weighted. For the walking costs of the complete
// BattoBot (nx = 108, 2 to 6 rows per residual) that is memory traffic more than arithmetic:
// about 7 zeroed and 8 added 108 x 108 matrices per node. Here the rows of the residuals that
// take Crocoddyl's generic Gauss-Newton approximation are stacked, and the sum's Hessian gets
// them in one product, straight into its matrices, as the gradient:
//
//   [Lxx Lxu; . Luu] += S^T diag(w Arr) S,   [Lx; Lu] += S^T (w Ar),
//   S = [Rx Ru] of those residuals, stacked.
//
// The same sum as CostModelSum's, to rounding (tests/test_compiled.py checks the model's
// derivatives against the Python model, which uses CostModelSum). What stays Crocoddyl's:
// costs that are not a plain CostModelResidual, and residuals with their own cost derivatives
// (the state and control residuals, whose Hessians are block-diagonal), which are evaluated
// and added as CostModelSum does. A residual defined in Python must not override
// calcCostDiff (Crocoddyl's own do not, but these two).
//
// Left unset: the gradients and Hessians of each stacked cost's own data (their residual and
// activation data are set); nothing in Crocoddyl's solvers reads them.
#pragma once

#include <memory>

#include <Eigen/Core>
#include <crocoddyl/core/costs/cost-sum.hpp>

namespace parawalk {

// The stacked residual rows, their weighted activation gradients w Ar and Hessians w Arr.
struct GaussNewtonScratch {
  Eigen::MatrixXd rows, weighted_rows;
  Eigen::VectorXd gradient, weights;
};

// What crocoddyl::CostModelSum::calcDiff(data, x, u) computes: Lx, Lu, Lxx, Lxu, Luu of `data`.
void cost_sum_derivatives(const crocoddyl::CostModelSum& model,
                          const std::shared_ptr<crocoddyl::CostDataSum>& data,
                          const Eigen::Ref<const Eigen::VectorXd>& x,
                          const Eigen::Ref<const Eigen::VectorXd>& u, GaussNewtonScratch& scratch);

}  // namespace parawalk
