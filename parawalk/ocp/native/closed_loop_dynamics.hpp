// Constrained forward dynamics of a closed-chain robot and its derivatives (paper Sec. III).
//
// Vectors are passed to Pinocchio as the types its library instantiates (ConstVectorRef, or
// VectorXd for constraintDynamics): other types would compile its algorithms here again.
//
// The C++ counterpart of parawalk.dynamics: the forward solve is Pinocchio's
// constraintDynamics, and the derivatives are either the paper's analytical derivation
// (eqs. 5, 9-20, as parawalk/dynamics/derivatives.py writes it out) or Pinocchio's
// computeConstraintDynamicsDerivatives. Both back-ends are cross-checked against the Python
// implementation and against finite differences in tests/test_compiled.py.
#pragma once

#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "pinocchio_constraints.hpp"  // first: the other Pinocchio headers include it

#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/compute-all-terms.hpp>
#include <pinocchio/algorithm/constrained-dynamics-derivatives.hpp>
#include <pinocchio/algorithm/constrained-dynamics.hpp>
#include <pinocchio/algorithm/frames-derivatives.hpp>
#include <pinocchio/algorithm/kinematics-derivatives.hpp>
#include <pinocchio/algorithm/rnea-derivatives.hpp>
#include <pinocchio/multibody.hpp>
#include <pinocchio/spatial.hpp>

namespace parawalk {

typedef pinocchio::RigidConstraintModelVector RigidConstraintModelVector;
typedef pinocchio::RigidConstraintDataVector RigidConstraintDataVector;
typedef Eigen::Matrix<double, 6, Eigen::Dynamic> Matrix6x;
typedef Eigen::Matrix<double, 3, Eigen::Dynamic> Matrix3x;
typedef Eigen::Matrix<double, 6, 6> Matrix6;
typedef Eigen::Matrix3d Matrix3;
// The vector type of the algorithms that Pinocchio's library instantiates: passing another
// expression type (a VectorXd, a segment) compiles the whole algorithm again here.
typedef Eigen::Ref<const Eigen::VectorXd> ConstVectorRef;

// Proximal parameter of the derivative solve, relative to the largest diagonal entry of the
// Delassus matrix (the value of parawalk.dynamics.derivatives.DERIVATIVE_MU_RELATIVE).
constexpr double kDerivativeMuRelative = 1e-10;

enum class Backend { Analytical, Pinocchio };

inline Backend backend_from_name(const std::string& name) {
  if (name == "analytical") return Backend::Analytical;
  if (name == "pinocchio") return Backend::Pinocchio;
  throw std::invalid_argument("unknown derivative back-end '" + name +
                              "'; choose one of ('analytical', 'pinocchio')");
}

// One constraint as the derivatives see it: a 6D weld or a 3D point constraint between the
// frames F1 (on joint1) and F2 (on joint2; 0 for a world contact), with Baumgarte gains.
struct Constraint {
  int size;
  pinocchio::JointIndex joint1, joint2;
  pinocchio::SE3 placement1, placement2;
  double kp, kd;
  Eigen::Index row;  // first row of its force in the stacked lambda
  bool is_contact() const { return joint2 == 0; }
};

// A Pinocchio data of `model` without the nv^3 tensors of the second-order derivatives, which
// none of the algorithms used here fills (5 MB of a complete BattoBot's 6 MB data). Pinocchio
// allocates and zeroes them first: copy one such data rather than calling this per node.
pinocchio::Data first_order_data(const pinocchio::Model& model);

// The forward solve's workspace for one set of constraints: a copy of `prototype` (a
// first_order_data of `model`) initialised for them, their constraint datas and the proximal
// settings.
struct DynamicsWorkspace {
  DynamicsWorkspace(const pinocchio::Model& model, const pinocchio::Data& prototype,
                    const RigidConstraintModelVector& models, double accuracy, double mu, int max_iter);
  pinocchio::Data data;
  RigidConstraintDataVector constraint_datas;
  pinocchio::ProximalSettings settings;
};

// Partial derivatives of the accelerations and the stacked constraint forces. ddq_dtau and
// dlambda_dtau are taken along the columns of the analytical derivatives' `tau_directions`
// (nv x m): the identity gives the full derivatives, the actuation's dtau/du the derivatives
// with respect to the controls, m = nu columns instead of nv.
struct Derivatives {
  void resize(Eigen::Index nv, Eigen::Index nc, Eigen::Index m) {
    ddq_dq.setZero(nv, nv);
    ddq_dv.setZero(nv, nv);
    ddq_dtau.setZero(nv, m);
    dlambda_dq.setZero(nc, nv);
    dlambda_dv.setZero(nc, nv);
    dlambda_dtau.setZero(nc, m);
  }
  Eigen::MatrixXd ddq_dq, ddq_dv, ddq_dtau, dlambda_dq, dlambda_dv, dlambda_dtau;
};

// Scratch matrices of the analytical derivatives, sized once.
struct AnalyticalScratch {
  void resize(Eigen::Index nv, Eigen::Index nc, std::size_t njoints) {
    minv.setZero(nv, nv);
    d_id.setZero(nv, 2 * nv);
    jac.setZero(nc, nv);
    da_dx.setZero(nc, 2 * nv);
    for (Matrix6x* m : {&v1_dq, &a1_dq, &a1_dv, &j1, &v2_dq, &a2_dq, &a2_dv, &j2}) m->setZero(6, nv);
    fext.assign(njoints, pinocchio::Force::Zero());
  }
  Eigen::MatrixXd minv, d_id, jac, da_dx, x, rhs, delassus, inverse, operator_, residual, step, y;
  Eigen::VectorXd tau_zero;
  Matrix6x v1_dq, a1_dq, a1_dv, j1, v2_dq, a2_dq, a2_dv, j2;
  std::vector<pinocchio::Force> fext;  // the type of the instantiated RNEA derivatives
};

// [f]x* of paper eq. 20, in Pinocchio's linear-then-angular order: [f]x* xi = -(xi x* f).
inline Matrix6 force_cross_matrix(const Eigen::Matrix<double, 6, 1>& f) {
  Matrix6 out = Matrix6::Zero();
  const Matrix3 lin = pinocchio::skew(Eigen::Vector3d(f.head<3>()));
  out.topRightCorner<3, 3>() = lin;
  out.bottomLeftCorner<3, 3>() = lin;
  out.bottomRightCorner<3, 3>() = pinocchio::skew(Eigen::Vector3d(f.tail<3>()));
  return out;
}

// Acceleration of a frame origin: a_lin + w x v_lin.
inline Eigen::Vector3d classical_acceleration(const pinocchio::Motion& nu, const pinocchio::Motion& a) {
  return a.linear() + nu.angular().cross(nu.linear());
}

// The proximal iterations of parawalk's proximal_solve (P <- P + (G + mu I)^{-1} (I - G P) from
// P = (G + mu I)^{-1}), run on the identity: the n x n operator P such that y = P rhs solves
// G y = rhs for every right-hand side (G's pseudo-inverse on consistent systems, as the
// iterations on each column converge to). Left in s.operator_; iterating on n columns instead of
// the 3 nv columns of the derivatives' right-hand side costs a third.
void proximal_operator(const Eigen::MatrixXd& G, double mu, double accuracy, int max_iter,
                       AnalyticalScratch& s);

// The paper's analytical derivatives (parawalk.dynamics.derivatives.analytical_derivatives).
// `kin` must hold the kinematics of (q, v) (it receives the RNEA derivatives: the first two
// terms of eq. 17, and the kinematic derivatives that the costs read afterwards); `cdatas` the
// relative placements 1M2 of the forward solve; `ddq`, `lambda` its solution. The torque
// derivatives are taken along `tau_directions` (see Derivatives): with the actuation's dtau/du
// (12 motors of a complete BattoBot's 54 joints) the last products shrink to its columns.
void analytical_derivatives(const pinocchio::Model& model, pinocchio::Data& kin,
                            const std::vector<Constraint>& constraints,
                            const RigidConstraintDataVector& cdatas, const Eigen::VectorXd& q,
                            const Eigen::VectorXd& v, const Eigen::VectorXd& ddq,
                            const Eigen::VectorXd& lambda, const Eigen::MatrixXd& tau_directions,
                            double accuracy, int max_iter, AnalyticalScratch& s, Derivatives& out);

}  // namespace parawalk
