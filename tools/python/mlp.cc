// neurodmc.Mlp: the multilayer network of Eq. 1 (tanh on every non-input layer).
#include "learner/mlp.h"

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "learner/weight_file.h"
#include "tools/python/bindings.h"

namespace neurodmc::python {

namespace {

namespace py = pybind11;
using learner::Mlp;

}  // namespace

void BindMlp(py::module_& module) {
  py::class_<Mlp>(module, "Mlp", "A multilayer feedforward network (Eqs. 1-4).")
      .def(py::init<std::vector<int>, bool>(), py::arg("layer_sizes"), py::arg("bias") = false,
           "layer_sizes from input to output, e.g. [4, 10, 2].")
      .def("initialize_random", &Mlp::InitializeRandom, py::arg("seed"), py::arg("scale"),
           "Every weight uniform in [-scale, scale], the same on every platform for a seed.")
      .def(
          "forward",
          [](const Mlp& mlp, const Eigen::VectorXd& input) -> Eigen::VectorXd {
            if (input.size() != mlp.num_inputs()) {
              throw std::invalid_argument("Mlp.forward: |input| = " + std::to_string(input.size()) +
                                          ", the network takes " +
                                          std::to_string(mlp.num_inputs()));
            }
            learner::ForwardPass pass = mlp.MakeForwardPass();
            mlp.Forward(input, &pass);
            return pass.layer_outputs.back();
          },
          py::arg("input"), "O^L for one input vector (Eq. 1).")
      .def_property(
          "weights", [](const Mlp& mlp) { return mlp.weights(); },
          [](Mlp& mlp, const std::vector<Eigen::MatrixXd>& weights) {
            if (weights.size() != mlp.weights().size()) {
              throw std::invalid_argument("Mlp.weights: " + std::to_string(weights.size()) +
                                          " matrices, the network has " +
                                          std::to_string(mlp.weights().size()));
            }
            for (std::size_t l = 0; l < weights.size(); ++l) {
              const Eigen::MatrixXd& w = mlp.weights()[l];
              if (weights[l].rows() != w.rows() || weights[l].cols() != w.cols()) {
                throw std::invalid_argument(
                    "Mlp.weights: matrix " + std::to_string(l) + " is " +
                    std::to_string(weights[l].rows()) + "×" + std::to_string(weights[l].cols()) +
                    ", expected " + std::to_string(w.rows()) + "×" + std::to_string(w.cols()));
              }
            }
            mlp.mutable_weights() = weights;
          },
          "weights[l] maps layer l to l+1: N^{l+1} × N^l (+1 column with bias).")
      .def_property_readonly("layer_sizes", &Mlp::layer_sizes)
      .def_property_readonly("has_bias", &Mlp::has_bias)
      .def_static(
          "load", [](const std::string& path) { return learner::LoadWeights(path); },
          py::arg("weight_file"),
          "A network from a weight file (e.g. final_weights.txt of an experiment).")
      .def(
          "save", [](const Mlp& mlp, const std::string& path) { learner::SaveWeights(mlp, path); },
          py::arg("weight_file"));
}

}  // namespace neurodmc::python
