#pragma once

#include <pybind11/pybind11.h>

namespace neurodmc::python {

// One concept per file; module.cc calls each in turn.
void BindPlant(pybind11::module_& module);              // plant.cc
void BindStepResponseModel(pybind11::module_& module);  // step_response_model.cc
void BindDmc(pybind11::module_& module);                // dmc.cc
void BindMlp(pybind11::module_& module);                // mlp.cc
void BindLearner(pybind11::module_& module);            // learner.cc
void BindRunScenario(pybind11::module_& module);        // run_scenario.cc

}  // namespace neurodmc::python
