// The compiled walking residuals (residuals.hpp).
#include "residuals.hpp"

#include <algorithm>

namespace parawalk {

void ResidualModelCoMVelocity::calc(const std::shared_ptr<ResidualDataAbstract>& data,
                                    const Eigen::Ref<const Eigen::VectorXd>& x,
                                    const Eigen::Ref<const Eigen::VectorXd>&) {
  auto* d = static_cast<ResidualDataCoMVelocity*>(data.get());
  d->q = x.head(state_->get_nq());
  d->v = x.tail(state_->get_nv());
  pinocchio::centerOfMass(*pin_model_, *d->pinocchio, ConstVectorRef(d->q), ConstVectorRef(d->v));
  data->r = d->pinocchio->vcom[0] - vref_;
}

void ResidualModelCoMVelocity::calcDiff(const std::shared_ptr<ResidualDataAbstract>& data,
                                        const Eigen::Ref<const Eigen::VectorXd>& x,
                                        const Eigen::Ref<const Eigen::VectorXd>&) {
  auto* d = static_cast<ResidualDataCoMVelocity*>(data.get());
  const Eigen::Index nv = state_->get_nv();
  d->q = x.head(state_->get_nq());
  d->v = x.tail(nv);
  pinocchio::jacobianCenterOfMass(*pin_model_, *d->pinocchio, ConstVectorRef(d->q), true);
  pinocchio::centerOfMass(*pin_model_, *d->pinocchio, ConstVectorRef(d->q), ConstVectorRef(d->v));
  d->dvcom_dq.setZero();
  pinocchio::getCenterOfMassVelocityDerivatives(*pin_model_, *d->pinocchio, d->dvcom_dq);
  data->Rx.leftCols(nv) = d->dvcom_dq;
  data->Rx.rightCols(nv) = d->pinocchio->Jcom;
}

void ResidualModelFlyHigh::calc(const std::shared_ptr<ResidualDataAbstract>& data,
                                const Eigen::Ref<const Eigen::VectorXd>&,
                                const Eigen::Ref<const Eigen::VectorXd>&) {
  auto* d = static_cast<ResidualDataFlyHigh*>(data.get());
  pinocchio::updateFramePlacement(*pin_model_, *d->pinocchio, frame_id_);
  const double z = d->pinocchio->oMf[frame_id_].translation()[2];
  d->weight = std::exp(std::min(-slope_ * (z - ground_height_), kMaxExponent));
  d->vxy = pinocchio::getFrameVelocity(*pin_model_, *d->pinocchio, frame_id_, pinocchio::LOCAL_WORLD_ALIGNED)
               .linear()
               .head<2>();
  data->r = d->weight * d->vxy;
}

void ResidualModelFlyHigh::calcDiff(const std::shared_ptr<ResidualDataAbstract>& data,
                                    const Eigen::Ref<const Eigen::VectorXd>&,
                                    const Eigen::Ref<const Eigen::VectorXd>&) {
  auto* d = static_cast<ResidualDataFlyHigh*>(data.get());
  const Eigen::Index nv = state_->get_nv();
  pinocchio::updateFramePlacement(*pin_model_, *d->pinocchio, frame_id_);
  d->dv_dq.setZero();
  d->dv_dv.setZero();
  // d(R v_local) = R dv - R [v]x J_ang: Pinocchio's LOCAL_WORLD_ALIGNED velocity derivatives
  // are not the derivatives of the world-aligned velocity.
  pinocchio::getFrameVelocityDerivatives(*pin_model_, *d->pinocchio, frame_id_, pinocchio::LOCAL, d->dv_dq,
                                         d->dv_dv);
  d->jac.setZero();
  pinocchio::getFrameJacobian(*pin_model_, *d->pinocchio, frame_id_, pinocchio::LOCAL, d->jac);
  const Eigen::Matrix3d& rot = d->pinocchio->oMf[frame_id_].rotation();
  const Eigen::Vector3d v_local =
      pinocchio::getFrameVelocity(*pin_model_, *d->pinocchio, frame_id_, pinocchio::LOCAL).linear();
  const Eigen::Matrix<double, 3, Eigen::Dynamic> dvw_dq =
      rot * (d->dv_dq.topRows<3>() - pinocchio::skew(v_local) * d->jac.bottomRows<3>());
  const Eigen::RowVectorXd dz_dq = (rot * d->jac.topRows<3>()).row(2);
  const double w = d->weight;
  data->Rx.leftCols(nv) = w * dvw_dq.topRows<2>() - slope_ * w * d->vxy * dz_dq;
  data->Rx.rightCols(nv) = w * (rot * d->dv_dv.topRows<3>()).topRows<2>();
}

}  // namespace parawalk
