// The compiled closed-loop action model (closed_loop_action_model.hpp).
#include "closed_loop_action_model.hpp"

#include <cmath>
#include <limits>
#include <memory>

namespace parawalk {

namespace {

void check_size(const char* name, const Eigen::Ref<const Eigen::VectorXd>& value, std::size_t size) {
  if (static_cast<std::size_t>(value.size()) != size)
    throw std::invalid_argument(std::string(name) + " must be a vector of size " + std::to_string(size) +
                                ", got shape (" + std::to_string(value.size()) + ",)");
}

}  // namespace

DifferentialActionModelClosedLoopFwdDynamics::DifferentialActionModelClosedLoopFwdDynamics(
    std::shared_ptr<crocoddyl::StateMultibody> state, std::shared_ptr<ActuationModelAbstract> actuation,
    std::shared_ptr<crocoddyl::CostModelSum> costs, const RigidConstraintModelVector& models,
    const std::vector<Constraint>& constraints, std::shared_ptr<crocoddyl::ContactModelMultiple> contacts,
    const std::vector<ExposedContact>& exposed, Backend backend, double accuracy, double mu, int max_iter)
    : DifferentialActionModelAbstract(state, actuation->get_nu(), costs->get_nr()),
      actuation_(actuation),
      costs_(costs),
      contacts_(contacts),
      models_(models),
      constraints_(constraints),
      exposed_(exposed),
      backend_(backend),
      accuracy_(accuracy),
      mu_(mu),
      max_iter_(max_iter),
      pinocchio_(state->get_pinocchio()),
      data_prototype_(first_order_data(*pinocchio_)),
      tau_identity_(Eigen::MatrixXd::Identity(state->get_nv(), state->get_nv())) {
  if (costs->get_nu() != nu_)
    throw std::invalid_argument("costs are built for nu = " + std::to_string(costs->get_nu()) +
                                " but the actuation has nu = " + std::to_string(nu_));
  nc_ = 0;
  for (const auto& c : constraints_) nc_ += c.size;
  u_lb_ = actuation_->get_u_lb();
  u_ub_ = actuation_->get_u_ub();
}

DifferentialActionDataClosedLoopFwdDynamics::DifferentialActionDataClosedLoopFwdDynamics(Model* const model)
    : DifferentialActionDataAbstract(static_cast<DifferentialActionModelAbstract*>(model)),
      pinocchio(model->get_data_prototype()),
      settings(model->get_accuracy(), model->get_mu(), model->get_max_iter()),
      actuation(model->get_actuation()->createData()),
      joint(std::make_shared<crocoddyl::JointDataAbstract>(model->get_state(), model->get_actuation(),
                                                           model->get_nu())),
      contacts(model->get_contacts()->createData(&pinocchio)),
      multibody(&pinocchio, actuation, joint, contacts),
      costs(model->get_costs()->createData(&multibody)),
      lambda_c(Eigen::VectorXd::Zero(model->get_nc())),
      dlambda_dx(Eigen::MatrixXd::Zero(model->get_nc(), model->get_state()->get_ndx())),
      dlambda_du(Eigen::MatrixXd::Zero(model->get_nc(), model->get_nu())),
      q(model->get_state()->get_nq()),
      v(model->get_state()->get_nv()),
      tau(model->get_state()->get_nv()) {
  costs->shareMemory(this);
  const pinocchio::Model& pin_model = *model->get_pinocchio();
  const RigidConstraintModelVector& models = model->get_constraint_models();
  if (model->get_backend() == Backend::Pinocchio) {
    dynamics =
        std::make_unique<DynamicsWorkspace>(pin_model, model->get_data_prototype(), models,
                                            model->get_accuracy(), model->get_mu(), model->get_max_iter());
  } else {
    for (const auto& m : models) constraint_datas.push_back(m.createData());
    pinocchio::initConstraintDynamics(pin_model, pinocchio, models, constraint_datas);
  }
  joint->dtau_du.setIdentity();
  // the analytical derivatives are taken along the controls (see calcDiff), Pinocchio's in full
  derivatives.resize(pin_model.nv, model->get_nc(),
                     model->get_backend() == Backend::Analytical ? model->get_nu() : pin_model.nv);
  scratch.resize(pin_model.nv, model->get_nc(), static_cast<std::size_t>(pin_model.njoints));
}

void DifferentialActionModelClosedLoopFwdDynamics::forward(Data* d,
                                                           const Eigen::Ref<const Eigen::VectorXd>& x,
                                                           const Eigen::Ref<const Eigen::VectorXd>* u) {
  const pinocchio::Model& model = *pinocchio_;
  d->q = x.head(state_->get_nq());
  d->v = x.tail(state_->get_nv());
  if (u) {
    actuation_->calc(d->actuation, x, *u);
    d->tau = d->actuation->tau;
    if (d->dynamics) {
      DynamicsWorkspace& w = *d->dynamics;
      d->xout = pinocchio::constraintDynamics(model, w.data, d->q, d->v, d->tau, models_, w.constraint_datas,
                                              w.settings);
      d->lambda_c = w.data.lambda_c;
    } else {
      d->xout = pinocchio::constraintDynamics(model, d->pinocchio, d->q, d->v, d->tau, models_,
                                              d->constraint_datas, d->settings);
      d->lambda_c = d->pinocchio.lambda_c;
    }
  }
  // What the costs' calc reads: placements and velocities of the joints, CoM position and
  // velocity, centroidal momentum (the forward solve leaves neither the joint velocities nor, on
  // the "pinocchio" back-end, anything in this data). The Jacobians follow in calcDiff.
  pinocchio::centerOfMass(model, d->pinocchio, ConstVectorRef(d->q), ConstVectorRef(d->v));
  pinocchio::computeCentroidalMomentum(model, d->pinocchio);
}

// Non-finite states and controls give a NaN cost rather than an exception: Crocoddyl evaluates
// the nodes in OpenMP threads, where an exception would end the process; its line search
// rejects the step. Called from Python, the model raises (parawalk.ocp.compiled).
void DifferentialActionModelClosedLoopFwdDynamics::calc(
    const std::shared_ptr<DifferentialActionDataAbstract>& data, const Eigen::Ref<const Eigen::VectorXd>& x,
    const Eigen::Ref<const Eigen::VectorXd>& u) {
  Data* d = static_cast<Data*>(data.get());
  check_size("state x", x, state_->get_nx());
  check_size("control u", u, nu_);
  if (!x.allFinite() || !u.allFinite()) {
    d->xout.setConstant(std::numeric_limits<double>::quiet_NaN());
    d->cost = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  forward(d, x, &u);
  d->joint->tau = u;  // the motor torques, as Crocoddyl's contact dynamics sets them
  d->joint->a = d->xout;
  for (const auto& e : exposed_) {
    auto& contact = d->contacts->contacts.find(e.name)->second;
    if (e.size == 6)
      contact->f = pinocchio::Force(Eigen::Matrix<double, 6, 1>(d->lambda_c.segment<6>(e.row)));
    else
      contact->f = pinocchio::Force(Eigen::Vector3d(d->lambda_c.segment<3>(e.row)), Eigen::Vector3d::Zero());
  }
  costs_->calc(d->costs, x, u);
  d->cost = d->costs->cost;
}

void DifferentialActionModelClosedLoopFwdDynamics::calc(
    const std::shared_ptr<DifferentialActionDataAbstract>& data, const Eigen::Ref<const Eigen::VectorXd>& x) {
  Data* d = static_cast<Data*>(data.get());
  check_size("state x", x, state_->get_nx());
  if (!x.allFinite()) {
    d->cost = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  forward(d, x, nullptr);
  costs_->calc(d->costs, x);
  d->cost = d->costs->cost;
}

// As Crocoddyl's own models, calcDiff assumes that calc ran last at the same (x, u).
void DifferentialActionModelClosedLoopFwdDynamics::calcDiff(
    const std::shared_ptr<DifferentialActionDataAbstract>& data, const Eigen::Ref<const Eigen::VectorXd>& x,
    const Eigen::Ref<const Eigen::VectorXd>& u) {
  Data* d = static_cast<Data*>(data.get());
  check_size("state x", x, state_->get_nx());
  check_size("control u", u, nu_);
  const pinocchio::Model& model = *pinocchio_;
  const Eigen::Index nv = state_->get_nv();
  Derivatives& der = d->derivatives;
  actuation_->calcDiff(d->actuation, x, u);
  const Eigen::MatrixXd& dtau_dx = d->actuation->dtau_dx;
  const Eigen::MatrixXd& dtau_du = d->actuation->dtau_du;
  const bool state_dependent = !dtau_dx.isZero(0.0);  // zero for the selection models
  // The analytical torque derivatives along dtau/du are the control derivatives themselves
  // (nu columns instead of nv); a state-dependent actuation needs them in full.
  const bool along_controls = backend_ == Backend::Analytical && !state_dependent;
  if (backend_ == Backend::Analytical) {
    // on the costs' data: it leaves there the kinematic derivatives that the costs read
    analytical_derivatives(model, d->pinocchio, constraints_, d->constraint_datas, d->q, d->v, d->xout,
                           d->lambda_c, along_controls ? dtau_du : tau_identity_, accuracy_, max_iter_,
                           d->scratch, der);
  } else {
    DynamicsWorkspace& w = *d->dynamics;
    pinocchio::computeConstraintDynamicsDerivatives(model, w.data, models_, w.constraint_datas, w.settings,
                                                    der.ddq_dq, der.ddq_dv, der.ddq_dtau, der.dlambda_dq,
                                                    der.dlambda_dv, der.dlambda_dtau);
    pinocchio::computeForwardKinematicsDerivatives(model, d->pinocchio, ConstVectorRef(d->q),
                                                   ConstVectorRef(d->v), ConstVectorRef(d->xout));
  }
  d->Fx.leftCols(nv) = der.ddq_dq;
  d->Fx.rightCols(nv) = der.ddq_dv;
  d->dlambda_dx.leftCols(nv) = der.dlambda_dq;
  d->dlambda_dx.rightCols(nv) = der.dlambda_dv;
  if (along_controls) {
    d->Fu = der.ddq_dtau;
    d->dlambda_du = der.dlambda_dtau;
  } else {
    d->Fu.noalias() = der.ddq_dtau * dtau_du;
    d->dlambda_du.noalias() = der.dlambda_dtau * dtau_du;
  }
  if (state_dependent) {
    d->Fx.noalias() += der.ddq_dtau * dtau_dx;
    d->dlambda_dx.noalias() += der.dlambda_dtau * dtau_dx;
  }
  d->joint->da_dx = d->Fx;
  d->joint->da_du = d->Fu;
  pinocchio::jacobianCenterOfMass(model, d->pinocchio, true);  // the derivatives refilled the joints
  for (const auto& e : exposed_) {
    auto& contact = d->contacts->contacts.find(e.name)->second;
    contact->df_dx = d->dlambda_dx.middleRows(e.row, e.size);
    contact->df_du = d->dlambda_du.middleRows(e.row, e.size);
  }
  cost_sum_derivatives(*costs_, d->costs, x, u, d->gauss_newton);
}

void DifferentialActionModelClosedLoopFwdDynamics::calcDiff(
    const std::shared_ptr<DifferentialActionDataAbstract>& data, const Eigen::Ref<const Eigen::VectorXd>& x) {
  Data* d = static_cast<Data*>(data.get());
  check_size("state x", x, state_->get_nx());
  d->scratch.tau_zero.setZero(state_->get_nv());
  pinocchio::computeForwardKinematicsDerivatives(*pinocchio_, d->pinocchio, ConstVectorRef(d->q),
                                                 ConstVectorRef(d->v), ConstVectorRef(d->scratch.tau_zero));
  pinocchio::jacobianCenterOfMass(*pinocchio_, d->pinocchio, true);
  costs_->calcDiff(d->costs, x);
}

std::shared_ptr<DifferentialActionDataAbstract> DifferentialActionModelClosedLoopFwdDynamics::createData() {
  return std::allocate_shared<Data>(Eigen::aligned_allocator<Data>(), this);
}

bool DifferentialActionModelClosedLoopFwdDynamics::checkData(
    const std::shared_ptr<DifferentialActionDataAbstract>& data) {
  return std::dynamic_pointer_cast<Data>(data) != nullptr;
}

void DifferentialActionModelClosedLoopFwdDynamics::quasiStatic(
    const std::shared_ptr<DifferentialActionDataAbstract>& data, Eigen::Ref<Eigen::VectorXd> u,
    const Eigen::Ref<const Eigen::VectorXd>& x, const std::size_t maxiter, const double tol) {
  check_size("state x", x, state_->get_nx());
  check_size("control u", u, nu_);
  Eigen::VectorXd x_rest = x;
  x_rest.tail(state_->get_nv()).setZero();
  u.setZero();
  for (std::size_t k = 0; k < maxiter; ++k) {
    calc(data, x_rest, u);
    calcDiff(data, x_rest, u);
    // the threshold decides the rank when the decomposition is computed: set it first
    Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(data->Fu.rows(), data->Fu.cols());
    cod.setThreshold(1e-8);
    cod.compute(data->Fu);
    const Eigen::VectorXd du = cod.solve(-data->xout);
    u += du;
    if (du.norm() <= tol) break;
  }
}

}  // namespace parawalk
