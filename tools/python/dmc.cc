// neurodmc.Dmc: one DMC move per sample, with the split ΔU_c = ΔU_m + ΔU_d (Eq. 11).
#include "controller/dmc.h"

#include <pybind11/eigen.h>

#include <stdexcept>
#include <string>

#include "tools/config/scenario.h"
#include "tools/python/bindings.h"

namespace neurodmc::python {

namespace {

namespace py = pybind11;
using controller::Dmc;

const char* StatusText(controller::DmcStatus status) {
  switch (status) {
    case controller::DmcStatus::kOk:
      return "ok";
    case controller::DmcStatus::kBadInputSize:
      return "y, d or r has the wrong length";
    case controller::DmcStatus::kNonFiniteInput:
      return "y, d or r holds a NaN or an infinity";
  }
  return "unknown status";
}

py::dict MovesToDict(const controller::DmcMoves& moves) {
  py::dict result;
  result["delta_u_model"] = moves.delta_u_model;
  result["delta_u_disturbance"] = moves.delta_u_disturbance;
  result["delta_u_total"] = moves.delta_u_total;
  result["u_dmc"] = moves.u_dmc;
  result["disturbance_estimate"] = moves.disturbance_estimate;
  result["constrained"] = moves.constrained;
  return result;
}

}  // namespace

void BindDmc(py::module_& module) {
  py::class_<Dmc>(module, "Dmc",
                  "Multivariable DMC (Eqs. 5-11). Each step moves U_c and the free response; "
                  "reset() returns to rest.")
      .def(py::init([](controller::StepResponseModel model, int prediction_horizon,
                       int control_horizon, const Eigen::VectorXd& output_weights,
                       const Eigen::VectorXd& move_suppression, bool feedforward) {
             controller::DmcTuning tuning;
             tuning.prediction_horizon = prediction_horizon;
             tuning.control_horizon = control_horizon;
             tuning.output_weights = output_weights;
             tuning.move_suppression = move_suppression;
             tuning.feedforward = feedforward;
             return Dmc(std::move(model), tuning);
           }),
           py::arg("model"), py::arg("prediction_horizon"), py::arg("control_horizon"),
           py::arg("output_weights"), py::arg("move_suppression"), py::arg("feedforward") = false,
           "Raises ValueError on bad sizes or horizons.")
      .def_static(
          "from_scenario",
          [](const std::string& path) {
            const config::Scenario scenario = config::LoadScenario(path);
            return Dmc(config::BuildModel(scenario), scenario.dmc);
          },
          py::arg("scenario_file"), "The scenario's model and DMC tuning (with its limits).")
      .def(
          "step",
          [](Dmc& dmc, const Eigen::VectorXd& y, const Eigen::VectorXd& d,
             const Eigen::VectorXd& r) {
            controller::DmcMoves moves = dmc.MakeMoves();
            const controller::DmcStatus status = dmc.Step(y, d, r, &moves);
            if (status != controller::DmcStatus::kOk) {
              throw std::invalid_argument(std::string("Dmc.step: ") + StatusText(status));
            }
            return MovesToDict(moves);
          },
          py::arg("y"), py::arg("d"), py::arg("r"),
          "One sample: measured CVs y, measured disturbances d, set points r (deviations). "
          "Returns the first moves: delta_u_model, delta_u_disturbance, delta_u_total, u_dmc, "
          "disturbance_estimate, constrained.")
      .def("reset", &Dmc::Reset)
      .def_property_readonly("dynamic_matrix",
                             [](const Dmc& dmc) -> Eigen::MatrixXd { return dmc.dynamic_matrix(); })
      .def_property_readonly("gain", [](const Dmc& dmc) -> Eigen::MatrixXd { return dmc.gain(); })
      .def_property_readonly("free_response",
                             [](const Dmc& dmc) -> Eigen::VectorXd { return dmc.free_response(); });
}

}  // namespace neurodmc::python
