// Crocoddyl differential action model of closed-chain dynamics under contacts, in C++.
//
// The compiled counterpart of parawalk.ocp.action_model.DifferentialActionModelClosedLoopFwdDynamics
// (that module's docstring describes the model): the same dynamics, forces and contact data,
// without a Python call per node, so that Crocoddyl's FDDP runs it at C++ speed and on several
// threads. It also holds the actuation on a selection of joints (the motors). Its running
// calcDiff sums the costs' derivatives with cost_sum_derivatives (one Gauss-Newton product for
// the residuals' Hessians, cost_derivatives.hpp), not with CostModelSum::calcDiff.
//
// Memory: each node's data owns one Pinocchio data (two with the "pinocchio" back-end, which
// differentiates the forward solve's own data), without the nv^3 second-order tensors that
// nothing here reads (5 of a complete BattoBot's 6 MB): about 1 MB per node. Unlike the Python
// model, no data is shared between nodes, so Crocoddyl may evaluate them in parallel.
#pragma once

#include <algorithm>
#include <sstream>

#include "closed_loop_dynamics.hpp"  // first: it includes Pinocchio's constraint headers
#include "cost_derivatives.hpp"

#include <Eigen/QR>
#include <crocoddyl/core/actuation-base.hpp>
#include <crocoddyl/core/costs/cost-sum.hpp>
#include <crocoddyl/core/diff-action-base.hpp>
#include <crocoddyl/core/utils/exception.hpp>
#include <crocoddyl/multibody/contacts/multiple-contacts.hpp>
#include <crocoddyl/multibody/data/contacts.hpp>
#include <crocoddyl/multibody/states/multibody.hpp>
#include <pinocchio/algorithm/centroidal.hpp>

namespace parawalk {

typedef crocoddyl::DifferentialActionModelAbstract DifferentialActionModelAbstract;
typedef crocoddyl::DifferentialActionDataAbstract DifferentialActionDataAbstract;
typedef crocoddyl::ActuationModelAbstract ActuationModelAbstract;
typedef crocoddyl::ActuationDataAbstract ActuationDataAbstract;

// tau = S^T u: the control drives the listed velocity indices one to one.
class ActuationModelJointSelection : public ActuationModelAbstract {
 public:
  EIGEN_MAKE_ALIGNED_OPERATOR_NEW
  ActuationModelJointSelection(std::shared_ptr<crocoddyl::StateAbstract> state,
                               const std::vector<int>& v_indices)
      : ActuationModelAbstract(state, v_indices.size()), v_indices_(v_indices) {
    const int nv = static_cast<int>(state->get_nv());
    for (int i : v_indices_)
      if (i < 0 || i >= nv)
        throw std::invalid_argument("v_indices must lie in [0, " + std::to_string(nv) + ")");
  }
  void calc(const std::shared_ptr<ActuationDataAbstract>& data, const Eigen::Ref<const Eigen::VectorXd>&,
            const Eigen::Ref<const Eigen::VectorXd>& u) override {
    data->tau.setZero();
    for (std::size_t k = 0; k < v_indices_.size(); ++k) data->tau[v_indices_[k]] = u[k];
  }
  void calcDiff(const std::shared_ptr<ActuationDataAbstract>&, const Eigen::Ref<const Eigen::VectorXd>&,
                const Eigen::Ref<const Eigen::VectorXd>&) override {}
  void commands(const std::shared_ptr<ActuationDataAbstract>& data, const Eigen::Ref<const Eigen::VectorXd>&,
                const Eigen::Ref<const Eigen::VectorXd>& tau) override {
    for (std::size_t k = 0; k < v_indices_.size(); ++k) data->u[k] = tau[v_indices_[k]];
  }
  void torqueTransform(const std::shared_ptr<ActuationDataAbstract>& data,
                       const Eigen::Ref<const Eigen::VectorXd>&,
                       const Eigen::Ref<const Eigen::VectorXd>&) override {
    data->Mtau.setZero();
    for (std::size_t k = 0; k < v_indices_.size(); ++k) data->Mtau(k, v_indices_[k]) = 1.0;
  }
  std::shared_ptr<ActuationDataAbstract> createData() override {
    auto data = std::allocate_shared<ActuationDataAbstract>(Eigen::aligned_allocator<ActuationDataAbstract>(),
                                                            static_cast<ActuationModelAbstract*>(this));
    for (std::size_t k = 0; k < v_indices_.size(); ++k) data->dtau_du(v_indices_[k], k) = 1.0;
    return data;
  }
  const std::vector<int>& get_v_indices() const { return v_indices_; }
  std::shared_ptr<crocoddyl::ActuationModelBase> cloneAsDouble() const override {
    return std::make_shared<ActuationModelJointSelection>(*this);
  }
  std::shared_ptr<crocoddyl::ActuationModelBase> cloneAsFloat() const override {
    throw std::logic_error("ActuationModelJointSelection is double only");
  }

 private:
  std::vector<int> v_indices_;
};

struct DifferentialActionDataClosedLoopFwdDynamics;

// A contact constraint also exposed to the costs as Crocoddyl contact data (by name).
struct ExposedContact {
  std::string name;
  Eigen::Index row;
  int size;
};

class DifferentialActionModelClosedLoopFwdDynamics : public DifferentialActionModelAbstract {
 public:
  EIGEN_MAKE_ALIGNED_OPERATOR_NEW
  typedef DifferentialActionModelAbstract Base;
  typedef DifferentialActionDataClosedLoopFwdDynamics Data;

  DifferentialActionModelClosedLoopFwdDynamics(
      std::shared_ptr<crocoddyl::StateMultibody> state, std::shared_ptr<ActuationModelAbstract> actuation,
      std::shared_ptr<crocoddyl::CostModelSum> costs, const RigidConstraintModelVector& models,
      const std::vector<Constraint>& constraints, std::shared_ptr<crocoddyl::ContactModelMultiple> contacts,
      const std::vector<ExposedContact>& exposed, Backend backend, double accuracy, double mu, int max_iter);

  void calc(const std::shared_ptr<DifferentialActionDataAbstract>& data,
            const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u) override;
  void calc(const std::shared_ptr<DifferentialActionDataAbstract>& data,
            const Eigen::Ref<const Eigen::VectorXd>& x) override;
  void calcDiff(const std::shared_ptr<DifferentialActionDataAbstract>& data,
                const Eigen::Ref<const Eigen::VectorXd>& x,
                const Eigen::Ref<const Eigen::VectorXd>& u) override;
  void calcDiff(const std::shared_ptr<DifferentialActionDataAbstract>& data,
                const Eigen::Ref<const Eigen::VectorXd>& x) override;
  std::shared_ptr<DifferentialActionDataAbstract> createData() override;
  bool checkData(const std::shared_ptr<DifferentialActionDataAbstract>& data) override;
  // Controls that hold x's configuration at rest: Gauss-Newton on ddq = 0, minimum-norm steps
  // (singular values of Fu below 1e-8 of the largest are dropped: the biped in double support
  // has controls that only produce internal forces).
  void quasiStatic(const std::shared_ptr<DifferentialActionDataAbstract>& data, Eigen::Ref<Eigen::VectorXd> u,
                   const Eigen::Ref<const Eigen::VectorXd>& x, const std::size_t maxiter = 100,
                   const double tol = 1e-9) override;
  void print(std::ostream& os) const override {
    os << "DifferentialActionModelClosedLoopFwdDynamics {nx=" << state_->get_nx() << ", nu=" << nu_
       << ", nc=" << nc_ << ", backend=" << (backend_ == Backend::Analytical ? "analytical" : "pinocchio")
       << "}";
  }

  const std::shared_ptr<ActuationModelAbstract>& get_actuation() const { return actuation_; }
  const std::shared_ptr<crocoddyl::CostModelSum>& get_costs() const { return costs_; }
  const std::shared_ptr<crocoddyl::ContactModelMultiple>& get_contacts() const { return contacts_; }
  const RigidConstraintModelVector& get_constraint_models() const { return models_; }
  const std::shared_ptr<pinocchio::Model>& get_pinocchio() const { return pinocchio_; }
  // What each node's data copies: a first_order_data of the model, built once.
  const pinocchio::Data& get_data_prototype() const { return data_prototype_; }
  double get_accuracy() const { return accuracy_; }
  double get_mu() const { return mu_; }
  int get_max_iter() const { return max_iter_; }
  Eigen::Index get_nc() const { return nc_; }
  Backend get_backend() const { return backend_; }
  std::shared_ptr<crocoddyl::DifferentialActionModelBase> cloneAsDouble() const override {
    return std::make_shared<DifferentialActionModelClosedLoopFwdDynamics>(*this);
  }
  std::shared_ptr<crocoddyl::DifferentialActionModelBase> cloneAsFloat() const override {
    throw std::logic_error("DifferentialActionModelClosedLoopFwdDynamics is double only");
  }

 private:
  void forward(Data* d, const Eigen::Ref<const Eigen::VectorXd>& x,
               const Eigen::Ref<const Eigen::VectorXd>* u);

  std::shared_ptr<ActuationModelAbstract> actuation_;
  std::shared_ptr<crocoddyl::CostModelSum> costs_;
  std::shared_ptr<crocoddyl::ContactModelMultiple> contacts_;
  RigidConstraintModelVector models_;
  std::vector<Constraint> constraints_;
  std::vector<ExposedContact> exposed_;
  Backend backend_;
  double accuracy_, mu_;
  int max_iter_;
  std::shared_ptr<pinocchio::Model> pinocchio_;
  pinocchio::Data data_prototype_;
  Eigen::MatrixXd tau_identity_;  // the torque directions of a state-dependent actuation
  Eigen::Index nc_;
};

struct DifferentialActionDataClosedLoopFwdDynamics : public DifferentialActionDataAbstract {
  EIGEN_MAKE_ALIGNED_OPERATOR_NEW
  typedef DifferentialActionModelClosedLoopFwdDynamics Model;

  explicit DifferentialActionDataClosedLoopFwdDynamics(Model* const model);

  // Filled by constraintDynamics (the analytical back-end), then by centerOfMass at the same
  // state in calc, and by the derivatives and jacobianCenterOfMass in calcDiff: the kinematics
  // that the costs read.
  pinocchio::Data pinocchio;
  // The forward solve's own data with the "pinocchio" back-end (its derivatives read it), else null.
  std::unique_ptr<DynamicsWorkspace> dynamics;
  RigidConstraintDataVector constraint_datas;
  pinocchio::ProximalSettings settings;
  std::shared_ptr<ActuationDataAbstract> actuation;
  std::shared_ptr<crocoddyl::JointDataAbstract> joint;
  std::shared_ptr<crocoddyl::ContactDataMultiple> contacts;
  crocoddyl::DataCollectorJointActMultibodyInContact multibody;
  std::shared_ptr<crocoddyl::CostDataSum> costs;
  Eigen::VectorXd lambda_c;
  Eigen::MatrixXd dlambda_dx, dlambda_du;
  Derivatives derivatives;
  AnalyticalScratch scratch;
  GaussNewtonScratch gauss_newton;  // of the costs' derivatives (cost_sum_derivatives)
  Eigen::VectorXd q, v, tau;        // of the last calc, as the vectors that Pinocchio instantiates
};

}  // namespace parawalk
