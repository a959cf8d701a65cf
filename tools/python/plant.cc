// neurodmc.Plant: a simulator made from a plant file or a scenario, advanced sample by sample.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "tools/config/plant_file.h"
#include "tools/config/scenario.h"
#include "tools/python/bindings.h"

namespace neurodmc::python {

namespace {

namespace py = pybind11;

// The simulator with the file it came from (names, units and steady state).
struct PythonPlant {
  config::PlantFile file;
  std::unique_ptr<plant::Plant> simulator;
};

PythonPlant MakeFromFile(config::PlantFile file) {
  std::unique_ptr<plant::Plant> simulator = config::MakePlant(file);
  return {std::move(file), std::move(simulator)};
}

const char* StatusText(plant::AdvanceStatus status) {
  switch (status) {
    case plant::AdvanceStatus::kOk:
      return "ok";
    case plant::AdvanceStatus::kBadInputSize:
      return "u or d has the wrong length";
    case plant::AdvanceStatus::kNonFiniteInput:
      return "u or d holds a NaN or an infinity";
    case plant::AdvanceStatus::kSolverFailure:
      return "the ODE integrator failed (the state is kept)";
    case plant::AdvanceStatus::kInvalidInput:
      return "an input is physically meaningless (the state is kept)";
  }
  return "unknown status";
}

std::vector<std::string> NamesOf(const std::vector<config::SignalInfo>& signals) {
  std::vector<std::string> names;
  for (const config::SignalInfo& s : signals) names.push_back(s.name);
  return names;
}

}  // namespace

void BindPlant(py::module_& module) {
  py::class_<PythonPlant>(module, "Plant",
                          "A sampled plant in deviation variables (y, u, d are deviations from "
                          "the plant file's steady state); inputs are held over a sample.")
      .def_static(
          "from_file",
          [](const std::string& path) { return MakeFromFile(config::LoadPlantFile(path)); },
          py::arg("plant_file"), "A fresh simulator of a plant file (plant/models/*.yaml).")
      .def_static(
          "from_scenario",
          [](const std::string& path) { return MakeFromFile(config::LoadScenario(path).plant); },
          py::arg("scenario_file"), "A fresh simulator of a scenario's plant.")
      .def(
          "advance",
          [](PythonPlant& p, const Eigen::VectorXd& u, const Eigen::VectorXd& d) {
            const plant::AdvanceStatus status = p.simulator->Advance(u, d);
            if (status != plant::AdvanceStatus::kOk) {
              throw std::invalid_argument(std::string("Plant.advance: ") + StatusText(status) +
                                          " (|u| = " + std::to_string(u.size()) +
                                          ", |d| = " + std::to_string(d.size()) + ")");
            }
            return p.simulator->output();
          },
          py::arg("u"), py::arg("d"),
          "Holds u and d over one sample and returns y at its end. Raises ValueError on a "
          "wrong size, a non-finite or meaningless input, or a solver failure.")
      .def(
          "reset", [](PythonPlant& p) { p.simulator->Reset(); }, "Back to the steady state.")
      .def_property_readonly(
          "output", [](const PythonPlant& p) -> Eigen::VectorXd { return p.simulator->output(); })
      .def_property_readonly("sample_time",
                             [](const PythonPlant& p) { return p.simulator->sample_time(); })
      .def_property_readonly("name", [](const PythonPlant& p) { return p.file.name; })
      .def_property_readonly("type", [](const PythonPlant& p) { return p.file.type; })
      .def_property_readonly("output_names",
                             [](const PythonPlant& p) { return NamesOf(p.file.outputs); })
      .def_property_readonly("input_names",
                             [](const PythonPlant& p) { return NamesOf(p.file.inputs); })
      .def_property_readonly("disturbance_names",
                             [](const PythonPlant& p) { return NamesOf(p.file.disturbances); })
      .def_property_readonly(
          "steady_state",
          [](const PythonPlant& p) {
            const config::SteadyState s = config::SteadyStateOf(p.file);
            py::dict result;
            result["outputs"] = s.outputs;
            result["inputs"] = s.inputs;
            result["disturbances"] = s.disturbances;
            return result;
          },
          "The absolute values the deviations are taken from: outputs, inputs, disturbances.");
}

}  // namespace neurodmc::python
