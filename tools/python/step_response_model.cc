// neurodmc.StepResponseModel: the DMC's model, as a scenario builds it.
#include "controller/step_response_model.h"

#include <pybind11/eigen.h>

#include <stdexcept>
#include <string>

#include "tools/config/scenario.h"
#include "tools/python/bindings.h"

namespace neurodmc::python {

namespace {

namespace py = pybind11;
using controller::StepResponseModel;

void CheckCoefficient(const StepResponseModel& model, int i) {
  if (i < 1 || i > model.horizon) {
    throw py::index_error("coefficient " + std::to_string(i) + " is outside 1.." +
                          std::to_string(model.horizon));
  }
}

}  // namespace

void BindStepResponseModel(py::module_& module) {
  py::class_<StepResponseModel>(module, "StepResponseModel",
                                "Step-response coefficients S_1..S_horizon of the CVs to unit "
                                "steps of each MV and each disturbance.")
      .def_static(
          "from_scenario",
          [](const std::string& path) { return config::BuildModel(config::LoadScenario(path)); },
          py::arg("scenario_file"),
          "The model the scenario's controller uses (transfer functions, step test or CSV).")
      .def_static("from_csv", &controller::ReadStepResponseCsv, py::arg("csv_file"))
      .def_readonly("sample_time", &StepResponseModel::sample_time)
      .def_readonly("horizon", &StepResponseModel::horizon)
      .def_readonly("input_steps", &StepResponseModel::input_steps,
                    "(horizon·ny) × nu: coefficient i of every CV is rows (i−1)·ny .. i·ny−1")
      .def_readonly("disturbance_steps", &StepResponseModel::disturbance_steps)
      .def_property_readonly("num_outputs", &StepResponseModel::num_outputs)
      .def_property_readonly("num_inputs", &StepResponseModel::num_inputs)
      .def_property_readonly("num_disturbances", &StepResponseModel::num_disturbances)
      .def(
          "input_step",
          [](const StepResponseModel& m, int i) -> Eigen::MatrixXd {
            CheckCoefficient(m, i);
            return m.input_step(i);
          },
          py::arg("i"), "S_i (1-based): ny × nu.")
      .def(
          "disturbance_step",
          [](const StepResponseModel& m, int i) -> Eigen::MatrixXd {
            CheckCoefficient(m, i);
            return m.disturbance_step(i);
          },
          py::arg("i"), "The disturbances' S_i (1-based): ny × nd.")
      .def("truncation_residual", &StepResponseModel::TruncationResidual);
}

}  // namespace neurodmc::python
