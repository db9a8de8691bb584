// Residuals of the walking OCP that Crocoddyl does not provide, in C++.
//
// The compiled counterparts of parawalk.ocp.residuals.ResidualModelCoMVelocity and
// ResidualModelFlyHigh (that module's docstring defines them). Unlike the Python ones, they
// read the kinematics from the collector's Pinocchio data, as Crocoddyl's own residuals do: the
// action model must leave the kinematics of (q, v) there in calc (computeAllTerms) and the
// kinematic derivatives in calcDiff (computeRNEADerivatives or
// computeForwardKinematicsDerivatives), which Crocoddyl's contact dynamics and both closed-loop
// action models do.
#pragma once

#include <cmath>

#include "pinocchio_constraints.hpp"  // first: the other Pinocchio headers include it

#include <crocoddyl/core/residual-base.hpp>
#include <crocoddyl/multibody/data/multibody.hpp>
#include <crocoddyl/multibody/states/multibody.hpp>
#include <pinocchio/algorithm/center-of-mass-derivatives.hpp>
#include <pinocchio/algorithm/center-of-mass.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/kinematics-derivatives.hpp>
#include <pinocchio/spatial.hpp>

namespace parawalk {

typedef crocoddyl::ResidualModelAbstract ResidualModelAbstract;
typedef Eigen::Ref<const Eigen::VectorXd> ConstVectorRef;
typedef crocoddyl::ResidualDataAbstract ResidualDataAbstract;

// The largest exponent of the fly-high weight: a foot far below the ground during a line search
// must not overflow (parawalk.ocp.residuals.MAX_EXPONENT).
constexpr double kMaxExponent = 30.0;

inline pinocchio::Data* collector_pinocchio(crocoddyl::DataCollectorAbstract* const data) {
  auto* d = dynamic_cast<crocoddyl::DataCollectorMultibody*>(data);
  if (!d)
    throw std::invalid_argument("the residual needs a DataCollectorMultibody (a multibody action model)");
  return d->pinocchio;
}

struct ResidualDataCoMVelocity : public ResidualDataAbstract {
  EIGEN_MAKE_ALIGNED_OPERATOR_NEW
  ResidualDataCoMVelocity(ResidualModelAbstract* const model, crocoddyl::DataCollectorAbstract* const data)
      : ResidualDataAbstract(model, data),
        pinocchio(collector_pinocchio(data)),
        dvcom_dq(3, model->get_state()->get_nv()),
        q(model->get_state()->get_nq()),
        v(model->get_state()->get_nv()) {}
  pinocchio::Data* pinocchio;
  Eigen::Matrix<double, 3, Eigen::Dynamic> dvcom_dq;
  Eigen::VectorXd q, v;  // the vector type that Pinocchio's library instantiates
};

// Centre-of-mass velocity minus a reference, in the world frame (3 rows).
class ResidualModelCoMVelocity : public ResidualModelAbstract {
 public:
  EIGEN_MAKE_ALIGNED_OPERATOR_NEW
  typedef ResidualModelAbstract Base;
  ResidualModelCoMVelocity(std::shared_ptr<crocoddyl::StateMultibody> state, const Eigen::Vector3d& vref,
                           std::size_t nu)
      : ResidualModelAbstract(state, 3, nu, true, true, false),
        vref_(vref),
        pin_model_(state->get_pinocchio()) {}

  // The subtree centres of mass and their velocities are computed here (a forward pass), not
  // read: not every action model leaves them in the collector's data (free dynamics by ABA).
  void calc(const std::shared_ptr<ResidualDataAbstract>& data, const Eigen::Ref<const Eigen::VectorXd>& x,
            const Eigen::Ref<const Eigen::VectorXd>&) override;
  void calcDiff(const std::shared_ptr<ResidualDataAbstract>& data, const Eigen::Ref<const Eigen::VectorXd>& x,
                const Eigen::Ref<const Eigen::VectorXd>&) override;
  std::shared_ptr<ResidualDataAbstract> createData(crocoddyl::DataCollectorAbstract* const data) override {
    return std::allocate_shared<ResidualDataCoMVelocity>(Eigen::aligned_allocator<ResidualDataCoMVelocity>(),
                                                         this, data);
  }
  void print(std::ostream& os) const override {
    os << "ResidualModelCoMVelocity {vref=" << vref_.transpose() << "}";
  }

  const Eigen::Vector3d& get_vref() const { return vref_; }
  void set_vref(const Eigen::Vector3d& vref) { vref_ = vref; }
  std::shared_ptr<crocoddyl::ResidualModelBase> cloneAsDouble() const override {
    return std::make_shared<ResidualModelCoMVelocity>(*this);
  }
  std::shared_ptr<crocoddyl::ResidualModelBase> cloneAsFloat() const override {
    throw std::logic_error("ResidualModelCoMVelocity is double only");
  }

 private:
  Eigen::Vector3d vref_;
  std::shared_ptr<pinocchio::Model> pin_model_;
};

struct ResidualDataFlyHigh : public ResidualDataAbstract {
  EIGEN_MAKE_ALIGNED_OPERATOR_NEW
  ResidualDataFlyHigh(ResidualModelAbstract* const model, crocoddyl::DataCollectorAbstract* const data)
      : ResidualDataAbstract(model, data),
        pinocchio(collector_pinocchio(data)),
        dv_dq(6, model->get_state()->get_nv()),
        dv_dv(6, model->get_state()->get_nv()),
        jac(6, model->get_state()->get_nv()) {
    dv_dq.setZero();
    dv_dv.setZero();
    jac.setZero();
  }
  pinocchio::Data* pinocchio;
  double weight = 1.0;
  Eigen::Vector2d vxy = Eigen::Vector2d::Zero();
  Eigen::Matrix<double, 6, Eigen::Dynamic> dv_dq, dv_dv, jac;
};

// Horizontal velocity of a foot weighted by its altitude, exp(-slope (z - z0)) v_xy (2 rows):
// moving the foot forward is cheap only once it is lifted.
class ResidualModelFlyHigh : public ResidualModelAbstract {
 public:
  EIGEN_MAKE_ALIGNED_OPERATOR_NEW
  typedef ResidualModelAbstract Base;
  ResidualModelFlyHigh(std::shared_ptr<crocoddyl::StateMultibody> state, pinocchio::FrameIndex frame_id,
                       double slope, std::size_t nu, double ground_height)
      : ResidualModelAbstract(state, 2, nu, true, true, false),
        frame_id_(frame_id),
        slope_(slope),
        ground_height_(ground_height),
        pin_model_(state->get_pinocchio()) {
    if (frame_id >= static_cast<pinocchio::FrameIndex>(pin_model_->nframes))
      throw std::invalid_argument("frame " + std::to_string(frame_id) + " is not a frame of the model");
  }

  void calc(const std::shared_ptr<ResidualDataAbstract>& data, const Eigen::Ref<const Eigen::VectorXd>&,
            const Eigen::Ref<const Eigen::VectorXd>&) override;
  void calcDiff(const std::shared_ptr<ResidualDataAbstract>& data, const Eigen::Ref<const Eigen::VectorXd>&,
                const Eigen::Ref<const Eigen::VectorXd>&) override;
  std::shared_ptr<ResidualDataAbstract> createData(crocoddyl::DataCollectorAbstract* const data) override {
    return std::allocate_shared<ResidualDataFlyHigh>(Eigen::aligned_allocator<ResidualDataFlyHigh>(), this,
                                                     data);
  }
  void print(std::ostream& os) const override {
    os << "ResidualModelFlyHigh {frame=" << pin_model_->frames[frame_id_].name << ", slope=" << slope_ << "}";
  }

  pinocchio::FrameIndex get_frame_id() const { return frame_id_; }
  double get_slope() const { return slope_; }
  double get_ground_height() const { return ground_height_; }
  std::shared_ptr<crocoddyl::ResidualModelBase> cloneAsDouble() const override {
    return std::make_shared<ResidualModelFlyHigh>(*this);
  }
  std::shared_ptr<crocoddyl::ResidualModelBase> cloneAsFloat() const override {
    throw std::logic_error("ResidualModelFlyHigh is double only");
  }

 private:
  pinocchio::FrameIndex frame_id_;
  double slope_, ground_height_;
  std::shared_ptr<pinocchio::Model> pin_model_;
};

}  // namespace parawalk
