// neurodmc.Learner: disturbance error learning (Eqs. 12-13), the BPP and the network of
// Fig. 2's feedforward half, one sample at a time.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "learner/disturbance_error_learner.h"
#include "tools/python/bindings.h"

namespace neurodmc::python {

namespace {

namespace py = pybind11;
using learner::DisturbanceErrorLearner;

// The learner with the paper's update. The filtered one (learner/LEARNING.md) needs the
// plant model's effect of the network's past outputs: run_scenario() runs it.
DisturbanceErrorLearner MakeLearner(learner::Mlp network, std::vector<int> delays,
                                    Eigen::VectorXd disturbance_scale, Eigen::VectorXd output_scale,
                                    double learning_rate) {
  learner::BppSpec bpp;
  bpp.delays = std::move(delays);
  bpp.disturbance_scale = std::move(disturbance_scale);
  learner::LearnerSpec spec;
  spec.learning_rate = learning_rate;
  spec.output_scale = std::move(output_scale);
  spec.update = learner::LearnerUpdate::kPaper;
  return DisturbanceErrorLearner(std::move(network), learner::Bpp(bpp), spec);
}

void CheckSize(const char* what, const Eigen::VectorXd& v, Eigen::Index size) {
  if (v.size() != size) {
    throw std::invalid_argument(std::string("Learner.step: |") + what + "| = " +
                                std::to_string(v.size()) + ", expected " + std::to_string(size));
  }
}

}  // namespace

void BindLearner(py::module_& module) {
  py::class_<DisturbanceErrorLearner>(
      module, "Learner",
      "Disturbance error learning with the paper's update (Eqs. 12-13): the BPP turns the "
      "measured disturbances D(k) into the network's input, the network gives "
      "U_n = output_scale * O^L, and ΔU_d(k) trains the pass that produced U_n(k-1).")
      .def(py::init(&MakeLearner), py::arg("network"), py::arg("delays"),
           py::arg("disturbance_scale"), py::arg("output_scale"), py::arg("learning_rate"),
           "delays: the BPP's, e.g. [0, 1, 2, 3] (input D(k-d) / disturbance_scale for each d); "
           "output_scale: one per MV, > 0; learning_rate: η of Eq. 2.")
      .def(
          "step",
          [](DisturbanceErrorLearner& l, const Eigen::VectorXd& disturbance,
             const Eigen::VectorXd& delta_u_disturbance, bool learn) {
            CheckSize("disturbance", disturbance, l.bpp().num_disturbances());
            CheckSize("delta_u_disturbance", delta_u_disturbance, l.num_outputs());
            Eigen::VectorXd u_network(l.num_outputs());
            const double squared_error = l.Step(disturbance, delta_u_disturbance, learn, u_network);
            return py::make_tuple(u_network, squared_error);
          },
          py::arg("disturbance"), py::arg("delta_u_disturbance"), py::arg("learn") = true,
          "One sample: learns from ΔU_d(k) (unless learn is False, or on the first sample), "
          "then pushes D(k) and returns (U_n(k), ‖ΔU_d / output_scale‖², 0 without learning).")
      .def("reset", &DisturbanceErrorLearner::Reset,
           "Forgets the BPP's history and the previous pass (the weights stay).")
      .def_property_readonly(
          "network", [](const DisturbanceErrorLearner& l) { return l.network(); },
          "A copy of the network, with the weights learned so far.")
      .def_property_readonly(
          "input", [](const DisturbanceErrorLearner& l) { return l.bpp().input(); },
          "The network's input after the last step (the BPP's).");
}

}  // namespace neurodmc::python
