// The Python module `neurodmc`: the in-process core with numpy arrays in and out.
//
//   Plant (plant file or scenario) ⇄ Dmc (step-response model) · Mlp · Learner
//   run_scenario(path) → the experiment neurodmc-experiment runs, its summary and CSVs
#include <pybind11/pybind11.h>

#include "common/config_error.h"
#include "tools/python/bindings.h"

PYBIND11_MODULE(neurodmc, module) {
  module.doc() =
      "neurodmc: DMC with a neural network learning the disturbance (Lee & Park 1992), "
      "in-process. Every vector and matrix is a numpy array of float64.";
  // A bad scenario or plant file raises ValueError with the file, the key and the reason.
  pybind11::register_exception<neurodmc::config::ConfigError>(module, "ConfigError",
                                                              PyExc_ValueError);
  neurodmc::python::BindPlant(module);
  neurodmc::python::BindStepResponseModel(module);
  neurodmc::python::BindDmc(module);
  neurodmc::python::BindMlp(module);
  neurodmc::python::BindLearner(module);
  neurodmc::python::BindRunScenario(module);
}
