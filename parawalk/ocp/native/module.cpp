// Python bindings of parawalk.ocp._native (Boost.Python, as Pinocchio's and Crocoddyl's own).
//
// The classes derive from Crocoddyl's Python classes, so that Crocoddyl's integrators, shooting
// problems and solvers take them and call them in C++. parawalk.ocp.compiled wraps them with
// the constructors of the Python implementation.
#include <boost/python.hpp>

#include "closed_loop_action_model.hpp"
#include "residuals.hpp"

namespace bp = boost::python;
using namespace parawalk;

namespace {

typedef DifferentialActionModelClosedLoopFwdDynamics DAM;
typedef DifferentialActionDataClosedLoopFwdDynamics DAD;
typedef std::shared_ptr<DifferentialActionDataAbstract> DataPtr;

std::shared_ptr<DAM> make_action_model(
    std::shared_ptr<crocoddyl::StateMultibody> state, std::shared_ptr<ActuationModelAbstract> actuation,
    std::shared_ptr<crocoddyl::CostModelSum> costs, const RigidConstraintModelVector& models,
    const bp::list& kp, const bp::list& kd, std::shared_ptr<crocoddyl::ContactModelMultiple> contacts,
    const bp::list& exposed, const std::string& backend, double accuracy, double mu, int max_iter) {
  const std::size_t n = models.size();
  if (static_cast<std::size_t>(bp::len(kp)) != n || static_cast<std::size_t>(bp::len(kd)) != n)
    throw std::invalid_argument("kp and kd need one gain per constraint");
  std::vector<Constraint> constraints;
  Eigen::Index row = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const auto& m = models[k];
    if (m.type != pinocchio::CONTACT_6D && m.type != pinocchio::CONTACT_3D)
      throw std::invalid_argument("constraints must be CONTACT_6D or CONTACT_3D");
    if (m.reference_frame != pinocchio::LOCAL)
      throw std::invalid_argument("constraints must be expressed in the LOCAL frame");
    const int size = m.type == pinocchio::CONTACT_6D ? 6 : 3;
    constraints.push_back(Constraint{size, m.joint1_id, m.joint2_id, m.joint1_placement, m.joint2_placement,
                                     bp::extract<double>(kp[k]), bp::extract<double>(kd[k]), row});
    row += size;
  }
  std::vector<ExposedContact> contacts_exposed;
  for (bp::ssize_t i = 0; i < bp::len(exposed); ++i) {
    const std::string name = bp::extract<std::string>(exposed[i][0]);
    const std::size_t k = bp::extract<std::size_t>(exposed[i][1]);
    if (k >= n) throw std::invalid_argument("exposed contact '" + name + "' names no constraint");
    if (contacts->get_contacts().find(name) == contacts->get_contacts().end())
      throw std::invalid_argument("exposed contact '" + name + "' is not in the contact model");
    contacts_exposed.push_back(ExposedContact{name, constraints[k].row, constraints[k].size});
  }
  return std::make_shared<DAM>(state, actuation, costs, models, constraints, contacts, contacts_exposed,
                               backend_from_name(backend), accuracy, mu, max_iter);
}

std::shared_ptr<ActuationModelJointSelection> make_actuation(std::shared_ptr<crocoddyl::StateMultibody> state,
                                                             const bp::object& v_indices) {
  std::vector<int> indices;
  for (bp::ssize_t i = 0; i < bp::len(v_indices); ++i) indices.push_back(bp::extract<int>(v_indices[i]));
  return std::make_shared<ActuationModelJointSelection>(state, indices);
}

std::shared_ptr<ResidualModelCoMVelocity> make_com_velocity(std::shared_ptr<crocoddyl::StateMultibody> state,
                                                            const Eigen::VectorXd& vref, std::size_t nu) {
  if (vref.size() != 3) throw std::invalid_argument("vref must have 3 entries");
  return std::make_shared<ResidualModelCoMVelocity>(state, Eigen::Vector3d(vref), nu);
}

template <class Model, class DataT>
void calc_xu(Model& self, const std::shared_ptr<DataT>& data, const Eigen::VectorXd& x,
             const Eigen::VectorXd& u) {
  self.calc(data, x, u);
}
template <class Model, class DataT>
void calc_x(Model& self, const std::shared_ptr<DataT>& data, const Eigen::VectorXd& x) {
  static_cast<typename Model::Base&>(self).calc(data, x);
}
template <class Model, class DataT>
void calcdiff_xu(Model& self, const std::shared_ptr<DataT>& data, const Eigen::VectorXd& x,
                 const Eigen::VectorXd& u) {
  self.calcDiff(data, x, u);
}
template <class Model, class DataT>
void calcdiff_x(Model& self, const std::shared_ptr<DataT>& data, const Eigen::VectorXd& x) {
  static_cast<typename Model::Base&>(self).calcDiff(data, x);
}

Eigen::VectorXd quasi_static(DAM& self, const DataPtr& data, const Eigen::VectorXd& x, std::size_t maxiter,
                             double tol) {
  Eigen::VectorXd u = Eigen::VectorXd::Zero(self.get_nu());
  self.quasiStatic(data, u, x, maxiter, tol);
  return u;
}

std::string backend_name(const DAM& self) {
  return self.get_backend() == Backend::Analytical ? "analytical" : "pinocchio";
}

// A matrix as a 2D array even with one column (Eigen's converter returns a vector then).
template <class Member>
bp::object matrix_2d(const Member& m) {
  return bp::object(m).attr("reshape")(m.rows(), m.cols());
}

template <class T>
std::string repr(const T& self) {
  std::ostringstream os;
  self.print(os);
  return os.str();
}

template <class Residual>
std::shared_ptr<ResidualDataAbstract> residual_data(Residual& self,
                                                    crocoddyl::DataCollectorAbstract* collector) {
  return self.createData(collector);
}

}  // namespace

BOOST_PYTHON_MODULE(_native) {
  bp::class_<ActuationModelJointSelection, bp::bases<ActuationModelAbstract>,
             std::shared_ptr<ActuationModelJointSelection>, boost::noncopyable>(
      "ActuationModelJointSelection",
      "tau = S^T u: the control drives the listed velocity indices one to one.", bp::no_init)
      .def("__init__", bp::make_constructor(&make_actuation, bp::default_call_policies(),
                                            (bp::arg("state"), bp::arg("v_indices"))))
      .def("calc", &calc_xu<ActuationModelJointSelection, ActuationDataAbstract>,
           (bp::arg("self"), "data", "x", "u"))
      .def("calcDiff", &calcdiff_xu<ActuationModelJointSelection, ActuationDataAbstract>,
           (bp::arg("self"), "data", "x", "u"))
      .def(
          "commands",
          +[](ActuationModelJointSelection& self, const std::shared_ptr<ActuationDataAbstract>& data,
              const Eigen::VectorXd& x, const Eigen::VectorXd& tau) { self.commands(data, x, tau); })
      .def(
          "torqueTransform",
          +[](ActuationModelJointSelection& self, const std::shared_ptr<ActuationDataAbstract>& data,
              const Eigen::VectorXd& x, const Eigen::VectorXd& u) { self.torqueTransform(data, x, u); })
      .def("createData", &ActuationModelJointSelection::createData);

  bp::class_<DAM, bp::bases<DifferentialActionModelAbstract>, std::shared_ptr<DAM>, boost::noncopyable>(
      "DifferentialActionModelClosedLoopFwdDynamics",
      "Constrained forward dynamics of a closed-chain robot, with costs (parawalk.ocp.compiled).",
      bp::no_init)
      .def("__init__", bp::make_constructor(&make_action_model, bp::default_call_policies(),
                                            (bp::arg("state"), "actuation", "costs", "models", "kp", "kd",
                                             "contacts", "exposed", "backend", "accuracy", "mu", "max_iter")))
      .def("calc", &calc_xu<DAM, DifferentialActionDataAbstract>, (bp::arg("self"), "data", "x", "u"))
      .def("calc", &calc_x<DAM, DifferentialActionDataAbstract>, (bp::arg("self"), "data", "x"))
      .def("calcDiff", &calcdiff_xu<DAM, DifferentialActionDataAbstract>, (bp::arg("self"), "data", "x", "u"))
      .def("calcDiff", &calcdiff_x<DAM, DifferentialActionDataAbstract>, (bp::arg("self"), "data", "x"))
      .def("createData", &DAM::createData)
      .def("quasiStatic", &quasi_static,
           (bp::arg("self"), "data", "x", bp::arg("maxiter") = 100, bp::arg("tol") = 1e-9),
           "Controls that hold the configuration of x at rest (Gauss-Newton on ddq = 0, minimum-norm steps).")
      .add_property("actuation",
                    bp::make_function(&DAM::get_actuation, bp::return_value_policy<bp::return_by_value>()))
      .add_property("costs",
                    bp::make_function(&DAM::get_costs, bp::return_value_policy<bp::return_by_value>()))
      .add_property("contacts",
                    bp::make_function(&DAM::get_contacts, bp::return_value_policy<bp::return_by_value>()))
      .add_property("nc", &DAM::get_nc)
      .add_property("backend", &backend_name)
      .def("__repr__", &repr<DAM>);

  bp::class_<DAD, bp::bases<DifferentialActionDataAbstract>, std::shared_ptr<DAD>, boost::noncopyable>(
      "DifferentialActionDataClosedLoopFwdDynamics", "Data of DifferentialActionModelClosedLoopFwdDynamics.",
      bp::no_init)
      .add_property("pinocchio", bp::make_getter(&DAD::pinocchio, bp::return_internal_reference<>()))
      .add_property("actuation",
                    bp::make_getter(&DAD::actuation, bp::return_value_policy<bp::return_by_value>()))
      .add_property("joint", bp::make_getter(&DAD::joint, bp::return_value_policy<bp::return_by_value>()))
      .add_property("contacts",
                    bp::make_getter(&DAD::contacts, bp::return_value_policy<bp::return_by_value>()))
      .add_property("multibody", bp::make_getter(&DAD::multibody, bp::return_internal_reference<>()))
      .add_property("costs", bp::make_getter(&DAD::costs, bp::return_value_policy<bp::return_by_value>()))
      .add_property("lambda_c",
                    bp::make_getter(&DAD::lambda_c, bp::return_value_policy<bp::return_by_value>()))
      .add_property(
          "dlambda_dx", +[](const DAD& d) { return matrix_2d(d.dlambda_dx); })
      .add_property("dlambda_du", +[](const DAD& d) { return matrix_2d(d.dlambda_du); });

  bp::class_<ResidualModelCoMVelocity, bp::bases<ResidualModelAbstract>,
             std::shared_ptr<ResidualModelCoMVelocity>, boost::noncopyable>(
      "ResidualModelCoMVelocity", "Centre-of-mass velocity minus a reference, in the world frame.",
      bp::no_init)
      .def("__init__", bp::make_constructor(&make_com_velocity, bp::default_call_policies(),
                                            (bp::arg("state"), "vref", "nu")))
      .def("calc", &calc_xu<ResidualModelCoMVelocity, ResidualDataAbstract>,
           (bp::arg("self"), "data", "x", "u"))
      .def("calc", &calc_x<ResidualModelCoMVelocity, ResidualDataAbstract>, (bp::arg("self"), "data", "x"))
      .def("calcDiff", &calcdiff_xu<ResidualModelCoMVelocity, ResidualDataAbstract>,
           (bp::arg("self"), "data", "x", "u"))
      .def("calcDiff", &calcdiff_x<ResidualModelCoMVelocity, ResidualDataAbstract>,
           (bp::arg("self"), "data", "x"))
      .def("createData", &residual_data<ResidualModelCoMVelocity>,
           bp::with_custodian_and_ward_postcall<0, 2>())
      .add_property("vref", bp::make_function(&ResidualModelCoMVelocity::get_vref,
                                              bp::return_value_policy<bp::return_by_value>()));

  bp::class_<ResidualModelFlyHigh, bp::bases<ResidualModelAbstract>, std::shared_ptr<ResidualModelFlyHigh>,
             boost::noncopyable>(
      "ResidualModelFlyHigh",
      "Horizontal foot velocity damped by the foot altitude: exp(-slope (z - z0)) v_xy.",
      bp::init<std::shared_ptr<crocoddyl::StateMultibody>, pinocchio::FrameIndex, double, std::size_t,
               double>((bp::arg("self"), "state", "frame_id", "slope", "nu", bp::arg("ground_height") = 0.0)))
      .def("calc", &calc_xu<ResidualModelFlyHigh, ResidualDataAbstract>, (bp::arg("self"), "data", "x", "u"))
      .def("calc", &calc_x<ResidualModelFlyHigh, ResidualDataAbstract>, (bp::arg("self"), "data", "x"))
      .def("calcDiff", &calcdiff_xu<ResidualModelFlyHigh, ResidualDataAbstract>,
           (bp::arg("self"), "data", "x", "u"))
      .def("calcDiff", &calcdiff_x<ResidualModelFlyHigh, ResidualDataAbstract>,
           (bp::arg("self"), "data", "x"))
      .def("createData", &residual_data<ResidualModelFlyHigh>, bp::with_custodian_and_ward_postcall<0, 2>())
      .add_property("frame_id", &ResidualModelFlyHigh::get_frame_id)
      .add_property("slope", &ResidualModelFlyHigh::get_slope)
      .add_property("ground_height", &ResidualModelFlyHigh::get_ground_height);

  bp::class_<ResidualDataCoMVelocity, bp::bases<ResidualDataAbstract>,
             std::shared_ptr<ResidualDataCoMVelocity>, boost::noncopyable>("ResidualDataCoMVelocity",
                                                                           bp::no_init);
  bp::class_<ResidualDataFlyHigh, bp::bases<ResidualDataAbstract>, std::shared_ptr<ResidualDataFlyHigh>,
             boost::noncopyable>("ResidualDataFlyHigh", bp::no_init)
      .def_readonly("weight", &ResidualDataFlyHigh::weight)
      .add_property(
          "vxy", bp::make_getter(&ResidualDataFlyHigh::vxy, bp::return_value_policy<bp::return_by_value>()));
}
