// The contact laws one at a time (for tests and analysis) and the engine's codes as Python
// enums: crack family and mode, bond and joint states.
#include <pybind11/native_enum.h>

#include "bind_util.hpp"
#include "gbm/models/flat_joint.hpp"
#include "gbm/models/linear.hpp"

namespace gbm_py {

namespace {

py::dict linear_single(double overlap, double shear_increment, double fs_old, double kn, double ks,
                       double mu) {
  const gbm::LinearUpdate u =
      gbm::LinearEvaluator::single(overlap, shear_increment, fs_old, kn, ks, mu);
  py::dict d;
  d["fn"] = u.fn;
  d["fs"] = u.fs;
  d["slip"] = u.slip;
  d["dissipated"] = u.dissipated;
  return d;
}

void export_enums(py::module_& m) {
  py::native_enum<gbm::CrackFamily>(m, "CrackFamily", "enum.IntEnum",
                                    "The link that failed (the crack log's family column).")
      .value("parallel_bond", gbm::kParallelBond, "a parallel bond, inside a grain")
      .value("smooth_joint", gbm::kSmoothJoint, "a smooth joint, on a grain boundary")
      .value("flat_joint", gbm::kFlatJoint, "one element of a flat joint")
      .finalize();
  py::native_enum<gbm::CrackMode>(m, "CrackMode", "enum.IntEnum",
                                  "How it failed (the crack log's mode column).")
      .value("tension", gbm::kTension)
      .value("shear", gbm::kShear)
      .finalize();
  py::native_enum<gbm::BondState>(m, "BondState", "enum.IntEnum",
                                  "PFC's pb_state: a parallel bond's state column.")
      .value("broke_tension", gbm::kBrokeTension)
      .value("broke_shear", gbm::kBrokeShear)
      .value("bonded", gbm::kBonded)
      .finalize();
  py::native_enum<gbm::JointState>(m, "JointState", "enum.IntEnum",
                                   "PFC's sj_state: a smooth joint's state column.")
      .value("unbonded", gbm::kJointUnbonded)
      .value("broke_tension", gbm::kJointBrokeTension)
      .value("broke_shear", gbm::kJointBrokeShear)
      .value("bonded", gbm::kJointBonded)
      .finalize();
  py::native_enum<gbm::FlatElementState>(
      m, "FlatElementState", "enum.IntEnum",
      "PFC's fj_state: one flat-joint element's state (the element_state column).")
      .value("unbonded", gbm::kFlatUnbonded)
      .value("broke_tension", gbm::kFlatBrokeTension)
      .value("broke_shear", gbm::kFlatBrokeShear)
      .value("bonded", gbm::kFlatBonded)
      .finalize();
}

}  // namespace

void export_models(py::module_& m) {
  m.def("linear_single", &linear_single, py::arg("overlap"), py::arg("shear_increment"),
        py::arg("fs_old"), py::arg("kn"), py::arg("ks"), py::arg("mu"));
  export_enums(m);
}

}  // namespace gbm_py
