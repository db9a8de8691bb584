// The derivatives of a Crocoddyl cost sum (cost_derivatives.hpp).
#include "cost_derivatives.hpp"

#include <typeinfo>

#include <crocoddyl/core/costs/residual.hpp>
#include <crocoddyl/core/residuals/control.hpp>
#include <crocoddyl/core/utils/exception.hpp>
#include <crocoddyl/multibody/residuals/state.hpp>

namespace parawalk {

namespace {

typedef crocoddyl::CostModelResidualTpl<double> CostModelResidual;

// The residual of `cost` when its Hessian can be stacked: a plain CostModelResidual whose
// residual takes the generic Gauss-Newton approximation; else null.
const crocoddyl::ResidualModelAbstract* stackable(const crocoddyl::CostModelAbstract& cost) {
  if (typeid(cost) != typeid(CostModelResidual)) return nullptr;
  const crocoddyl::ResidualModelAbstract* residual = cost.get_residual().get();
  if (dynamic_cast<const crocoddyl::ResidualModelStateTpl<double>*>(residual) ||
      dynamic_cast<const crocoddyl::ResidualModelControlTpl<double>*>(residual))
    return nullptr;
  return residual;
}

}  // namespace

void cost_sum_derivatives(const crocoddyl::CostModelSum& model,
                          const std::shared_ptr<crocoddyl::CostDataSum>& data,
                          const Eigen::Ref<const Eigen::VectorXd>& x,
                          const Eigen::Ref<const Eigen::VectorXd>& u, GaussNewtonScratch& s) {
  const auto& costs = model.get_costs();
  if (data->costs.size() != costs.size())
    throw_pretty("Invalid argument: it doesn't match the number of cost datas and models");
  const Eigen::Index ndx = static_cast<Eigen::Index>(model.get_state()->get_ndx());
  const Eigen::Index nv = static_cast<Eigen::Index>(model.get_state()->get_nv());
  const Eigen::Index nu = static_cast<Eigen::Index>(model.get_nu());
  Eigen::Index n_rows = 0;
  for (const auto& item : costs)
    if (item.second->active && stackable(*item.second->cost))
      n_rows += item.second->cost->get_residual()->get_nr();
  s.rows.setZero(n_rows, ndx + nu);
  s.gradient.resize(n_rows);
  s.weights.resize(n_rows);
  data->Lx.setZero();
  data->Lu.setZero();
  data->Lxx.setZero();
  data->Lxu.setZero();
  data->Luu.setZero();
  Eigen::Index row = 0;
  auto it_d = data->costs.begin();
  for (auto it_m = costs.begin(); it_m != costs.end(); ++it_m, ++it_d) {
    const crocoddyl::CostItem& item = *it_m->second;
    if (!item.active) continue;
    const std::shared_ptr<crocoddyl::CostDataAbstract>& d = it_d->second;
    const crocoddyl::ResidualModelAbstract* residual = stackable(*item.cost);
    const double w = item.weight;
    if (!residual) {  // as CostModelSum
      item.cost->calcDiff(d, x, u);
      data->Lx += w * d->Lx;
      data->Lu += w * d->Lu;
      data->Lxx += w * d->Lxx;
      data->Lxu += w * d->Lxu;
      data->Luu += w * d->Luu;
      continue;
    }
    // CostModelResidual::calcDiff up to its Gauss-Newton step (ResidualModelAbstract::calcCostDiff),
    // which reads only the columns of Rx and Ru that the residual depends on
    item.cost->get_residual()->calcDiff(d->residual, x, u);
    item.cost->get_activation()->calcDiff(d->activation, d->residual->r);
    const Eigen::Index nr = static_cast<Eigen::Index>(residual->get_nr());
    const Eigen::MatrixXd& rx = d->residual->Rx;
    if (residual->get_q_dependent()) s.rows.block(row, 0, nr, nv) = rx.leftCols(nv);
    if (residual->get_v_dependent()) s.rows.block(row, nv, nr, nv) = rx.rightCols(nv);
    if (residual->get_u_dependent() && nu != 0) s.rows.block(row, ndx, nr, nu) = d->residual->Ru;
    s.gradient.segment(row, nr) = w * d->activation->Ar;
    s.weights.segment(row, nr) = w * d->activation->Arr.diagonal();
    row += nr;
  }
  if (n_rows == 0) return;
  s.weighted_rows.noalias() = s.weights.asDiagonal() * s.rows;
  const auto rows_x = s.rows.leftCols(ndx), rows_u = s.rows.rightCols(nu);
  data->Lx.noalias() += rows_x.transpose() * s.gradient;
  data->Lxx.noalias() += rows_x.transpose() * s.weighted_rows.leftCols(ndx);
  if (nu == 0) return;
  data->Lu.noalias() += rows_u.transpose() * s.gradient;
  data->Lxu.noalias() += rows_x.transpose() * s.weighted_rows.rightCols(nu);
  data->Luu.noalias() += rows_u.transpose() * s.weighted_rows.rightCols(nu);
}

}  // namespace parawalk
