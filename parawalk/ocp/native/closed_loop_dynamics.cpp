// The paper's analytical derivatives of the closed-loop dynamics (closed_loop_dynamics.hpp).
#include "closed_loop_dynamics.hpp"

namespace parawalk {

pinocchio::Data first_order_data(const pinocchio::Model& model) {
  pinocchio::Data data(model);
  for (auto* tensor : {&data.d2tau_dqdq, &data.d2tau_dvdv, &data.d2tau_dqdv, &data.d2tau_dadq})
    tensor->resize(0, 0, 0);
  return data;
}

DynamicsWorkspace::DynamicsWorkspace(const pinocchio::Model& model, const pinocchio::Data& prototype,
                                     const RigidConstraintModelVector& models, double accuracy, double mu,
                                     int max_iter)
    : data(prototype), settings(accuracy, mu, max_iter) {
  for (const auto& m : models) constraint_datas.push_back(m.createData());
  pinocchio::initConstraintDynamics(model, data, models, constraint_datas);
}

void proximal_operator(const Eigen::MatrixXd& G, double mu, double accuracy, int max_iter,
                       AnalyticalScratch& s) {
  const Eigen::Index n = G.rows();
  Eigen::LLT<Eigen::MatrixXd> llt(G + mu * Eigen::MatrixXd::Identity(n, n));
  if (llt.info() != Eigen::Success) throw std::runtime_error("Cholesky factorisation of G + mu I failed");
  s.inverse = llt.solve(Eigen::MatrixXd::Identity(n, n));
  s.operator_ = s.inverse;  // P_0 = (G + mu I)^{-1}
  for (int k = 0; k < max_iter; ++k) {
    s.residual.noalias() = -G * s.operator_;  // I - G P
    s.residual.diagonal().array() += 1.0;
    s.step.noalias() = s.inverse * s.residual;
    s.operator_ += s.step;
    if (s.step.cwiseAbs().maxCoeff() <= accuracy * std::max(1.0, s.operator_.cwiseAbs().maxCoeff())) break;
  }
}

// The paper's analytical derivatives (parawalk.dynamics.derivatives.analytical_derivatives).
// `kin` must hold the kinematics of (q, v) (it receives the RNEA derivatives: the first two
// terms of eq. 17, and the kinematic derivatives that the costs read afterwards); `cdatas` the
// relative placements 1M2 of the forward solve; `ddq`, `lambda` its solution.
void analytical_derivatives(const pinocchio::Model& model, pinocchio::Data& kin,
                            const std::vector<Constraint>& constraints,
                            const RigidConstraintDataVector& cdatas, const Eigen::VectorXd& q,
                            const Eigen::VectorXd& v, const Eigen::VectorXd& ddq,
                            const Eigen::VectorXd& lambda, const Eigen::MatrixXd& tau_directions,
                            double accuracy, int max_iter, AnalyticalScratch& s, Derivatives& out) {
  using pinocchio::Force;
  using pinocchio::Motion;
  using pinocchio::SE3;
  using pinocchio::skew;
  const Eigen::Index nv = model.nv;
  const Eigen::Index nc = lambda.size();
  // M^{-1} from an ABA pass (computeMinverse(model, data, q) is not instantiated by Pinocchio's
  // library: compiling it here takes minutes); the RNEA derivatives below refill the kinematics.
  s.tau_zero.setZero(nv);
  pinocchio::aba(model, kin, ConstVectorRef(q), ConstVectorRef(v), ConstVectorRef(s.tau_zero),
                 pinocchio::Convention::WORLD);
  pinocchio::computeMinverse(model, kin);
  s.minv = kin.Minv.selfadjointView<Eigen::Upper>();
  // External forces of the constraints on the joints, in the joint frames (eq. 18).
  for (auto& f : s.fext) f.setZero();
  for (std::size_t k = 0; k < constraints.size(); ++k) {
    const Constraint& c = constraints[k];
    const SE3& m12 = cdatas[k].c1Mc2;
    if (c.size == 6) {
      const Force f(Eigen::Matrix<double, 6, 1>(lambda.segment<6>(c.row)));
      s.fext[c.joint1] += c.placement1.act(f);
      if (!c.is_contact()) s.fext[c.joint2] -= (c.placement2 * m12.inverse()).act(f);
    } else {
      const Eigen::Vector3d lam = lambda.segment<3>(c.row);
      s.fext[c.joint1] += c.placement1.act(Force(lam, Eigen::Vector3d::Zero()));
      if (!c.is_contact())
        s.fext[c.joint2] -=
            c.placement2.act(Force(m12.rotation().transpose() * lam, Eigen::Vector3d::Zero()));
    }
  }
  kin.dtau_dq.setZero();
  kin.dtau_dv.setZero();
  pinocchio::computeRNEADerivatives(model, kin, ConstVectorRef(q), ConstVectorRef(v), ConstVectorRef(ddq),
                                    s.fext);
  s.d_id.leftCols(nv) = kin.dtau_dq;
  s.d_id.rightCols(nv) = kin.dtau_dv;
  for (std::size_t k = 0; k < constraints.size(); ++k) {
    const Constraint& c = constraints[k];
    const SE3& m12 = cdatas[k].c1Mc2;
    for (Matrix6x* m : {&s.v1_dq, &s.a1_dq, &s.a1_dv, &s.j1}) m->setZero();
    pinocchio::getFrameAccelerationDerivatives(model, kin, c.joint1, c.placement1, pinocchio::LOCAL, s.v1_dq,
                                               s.a1_dq, s.a1_dv, s.j1);
    const Motion nu1 = c.placement1.actInv(kin.v[c.joint1]);
    if (!c.is_contact()) {
      for (Matrix6x* m : {&s.v2_dq, &s.a2_dq, &s.a2_dv, &s.j2}) m->setZero();
      pinocchio::getFrameAccelerationDerivatives(model, kin, c.joint2, c.placement2, pinocchio::LOCAL,
                                                 s.v2_dq, s.a2_dq, s.a2_dv, s.j2);
    }
    auto jc = s.jac.middleRows(c.row, c.size);
    auto da_dq = s.da_dx.block(c.row, 0, c.size, nv);
    auto da_dv = s.da_dx.block(c.row, nv, c.size, nv);
    if (c.size == 3) {
      // 3D point constraint (parawalk.dynamics.derivatives._point_constraint_terms).
      const Matrix3 w1 = skew(nu1.angular()), vl1 = skew(nu1.linear());
      jc = s.j1.topRows<3>();
      da_dq = s.a1_dq.topRows<3>() + w1 * s.v1_dq.topRows<3>() - vl1 * s.v1_dq.bottomRows<3>();
      da_dv = s.a1_dv.topRows<3>() + w1 * s.j1.topRows<3>() - vl1 * s.j1.bottomRows<3>();
      Matrix3x dvel_dq = s.v1_dq.topRows<3>();
      if (!c.is_contact()) {
        const Motion nu2 = c.placement2.actInv(kin.v[c.joint2]);
        const Eigen::Vector3d acc2 = classical_acceleration(nu2, c.placement2.actInv(kin.a[c.joint2]));
        const Matrix3 w2 = skew(nu2.angular()), vl2 = skew(nu2.linear());
        const Matrix3x acc2_dq =
            s.a2_dq.topRows<3>() + w2 * s.v2_dq.topRows<3>() - vl2 * s.v2_dq.bottomRows<3>();
        const Matrix3x acc2_dv = s.a2_dv.topRows<3>() + w2 * s.j2.topRows<3>() - vl2 * s.j2.bottomRows<3>();
        const Matrix3& r12 = m12.rotation();
        const auto ang1 = s.j1.bottomRows<3>();
        const auto ang2 = s.j2.bottomRows<3>();
        jc -= r12 * s.j2.topRows<3>();
        da_dq -= r12 * (acc2_dq - skew(acc2) * ang2) + skew(Eigen::Vector3d(r12 * acc2)) * ang1;
        da_dv -= r12 * acc2_dv;
        dvel_dq -= r12 * (s.v2_dq.topRows<3>() - skew(nu2.linear()) * ang2) +
                   skew(Eigen::Vector3d(r12 * nu2.linear())) * ang1;
        const Eigen::Vector3d lam = lambda.segment<3>(c.row);
        s.d_id.leftCols(nv).noalias() -=
            s.j2.topRows<3>().transpose() *
            (r12.transpose() * skew(lam) * ang1 - skew(Eigen::Vector3d(r12.transpose() * lam)) * ang2);
      }
      if (c.kd != 0.0) {
        da_dq += c.kd * dvel_dq;
        da_dv += c.kd * jc;
      }
      if (c.kp != 0.0) da_dq += c.kp * (jc - skew(m12.translation()) * s.j1.bottomRows<3>());
      continue;
    }
    // 6D constraint: gamma_1 (eq. 11), and for a closure -gamma_2 (eq. 13) and gamma_3 (eq. 15).
    jc = s.j1;
    da_dq = s.a1_dq;
    da_dv = s.a1_dv;
    Matrix6x dnu_dq = s.v1_dq;
    const Matrix6 x21 = m12.inverse().toActionMatrix();
    if (!c.is_contact()) {
      const Matrix6 x12 = m12.toActionMatrix();
      const Matrix6x j2_1 = x12 * s.j2;  // 1J_2
      const Matrix6x x12_v2_dq = x12 * s.v2_dq;
      const Motion nu2_1 = m12.act(c.placement2.actInv(kin.v[c.joint2]));  // 1X2 2nu_2
      const Motion a2_1 = m12.act(c.placement2.actInv(kin.a[c.joint2]));   // 1X2 2a_2
      jc -= j2_1;                                                          // eq. 8: J = 1J_1 - 1X2 2J_2
      const Matrix6 ad_nu1 = nu1.toActionMatrix(), ad_nu2 = nu2_1.toActionMatrix();
      const Matrix6x nu2_jc = ad_nu2 * jc;
      da_dq -= x12 * s.a2_dq + a2_1.toActionMatrix() * jc;
      da_dq += ad_nu1 * (nu2_jc + x12_v2_dq) - ad_nu2 * s.v1_dq;
      da_dv += ad_nu1 * j2_1 - ad_nu2 * s.j1 - x12 * s.a2_dv;
      dnu_dq = s.v1_dq - nu2_jc - x12_v2_dq;
      // eq. 19: the closure force re-expressed on the second joint
      const Eigen::Matrix<double, 6, 1> f2 =
          m12.actInv(Force(Eigen::Matrix<double, 6, 1>(lambda.segment<6>(c.row)))).toVector();
      s.d_id.leftCols(nv).noalias() -= s.j2.transpose() * (force_cross_matrix(f2) * (x21 * jc));
    }
    if (c.kd != 0.0) {
      da_dq += c.kd * dnu_dq;
      da_dv += c.kd * jc;
    }
    if (c.kp != 0.0) {  // e = -log6(1M2): de/dq = Jlog6(1M2) 2X1 J
      Matrix6 jlog;
      pinocchio::Jlog6(m12, jlog);
      da_dq += c.kp * (jlog * (x21 * jc));
    }
  }
  // K^{-1} of eq. 5 by elimination through the Delassus matrix G = J M^{-1} J^T.
  const Eigen::Index m = tau_directions.cols();
  out.ddq_dtau.resize(nv, m);
  out.ddq_dtau.noalias() = s.minv * tau_directions;
  if (nc == 0) {
    out.ddq_dq.noalias() = -s.minv * s.d_id.leftCols(nv);
    out.ddq_dv.noalias() = -s.minv * s.d_id.rightCols(nv);
    out.dlambda_dtau.resize(0, m);
    return;
  }
  s.x.noalias() = s.minv * s.jac.transpose();
  s.rhs.resize(nc, 2 * nv + m);
  s.rhs.leftCols(2 * nv) = s.da_dx;
  s.rhs.leftCols(2 * nv).noalias() -= s.x.transpose() * s.d_id;
  s.rhs.rightCols(m).noalias() = s.x.transpose() * tau_directions;
  s.delassus.noalias() = s.jac * s.x;
  const double mu = kDerivativeMuRelative * s.delassus.diagonal().maxCoeff();
  proximal_operator(s.delassus, mu, accuracy, max_iter, s);
  s.y.noalias() = s.operator_ * s.rhs;
  // d lambda = -y; d ddq = [-M^{-1} dID, M^{-1} T] + X d lambda
  out.dlambda_dq = -s.y.leftCols(nv);
  out.dlambda_dv = -s.y.middleCols(nv, nv);
  out.dlambda_dtau = -s.y.rightCols(m);
  out.ddq_dq.noalias() = -s.minv * s.d_id.leftCols(nv);
  out.ddq_dq.noalias() += s.x * out.dlambda_dq;
  out.ddq_dv.noalias() = -s.minv * s.d_id.rightCols(nv);
  out.ddq_dv.noalias() += s.x * out.dlambda_dv;
  out.ddq_dtau.noalias() += s.x * out.dlambda_dtau;
}

}  // namespace parawalk
