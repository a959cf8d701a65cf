// neurodmc.run_scenario: one experiment of neurodmc-experiment, in this process, with the
// same code (tools/experiment), so that its numbers equal the command line's.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <Eigen/Core>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "tools/config/scenario.h"
#include "tools/experiment/experiment_catalog.h"
#include "tools/python/bindings.h"

namespace neurodmc::python {

namespace {

namespace py = pybind11;

// A CSV the experiment wrote (a header, then numbers) as {column: 1-D array}.
py::dict ReadCsvColumns(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path.string() + ": empty");
  std::vector<std::string> header;
  for (std::istringstream cells(line); std::getline(cells, line, ',');) header.push_back(line);
  std::vector<std::vector<double>> columns(header.size());
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::istringstream cells(line);
    std::string cell;
    for (std::size_t c = 0; c < header.size(); ++c) {
      if (!std::getline(cells, cell, ',')) {
        throw std::runtime_error(path.string() + ": a row with fewer than " +
                                 std::to_string(header.size()) + " cells");
      }
      columns[c].push_back(std::stod(cell));
    }
  }
  py::dict result;
  for (std::size_t c = 0; c < header.size(); ++c) {
    result[py::str(header[c])] = Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(
        columns[c].data(), static_cast<Eigen::Index>(columns[c].size())));
  }
  return result;
}

// Every CSV of the experiment's folder, by file stem (e.g. "nn_last_cycle").
py::dict ReadTimeSeries(const std::string& folder) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (entry.path().extension() == ".csv") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  py::dict result;
  for (const std::filesystem::path& file : files) {
    result[py::str(file.stem().string())] = ReadCsvColumns(file);
  }
  return result;
}

py::dict RunScenario(const std::string& scenario_file, const std::string& experiment, int cycles,
                     std::optional<std::string> out, bool plots) {
  const experiment::ExperimentEntry& entry = experiment::FindExperiment(experiment);
  config::Scenario scenario = config::LoadScenario(scenario_file);
  if (cycles < 0) throw std::invalid_argument("cycles must be ≥ 0 (0: the scenario's)");
  if (cycles > 0) experiment::OverrideCycles(cycles, &scenario);
  if (!out)
    out = py::module_::import("tempfile")
              .attr("mkdtemp")(py::arg("prefix") = "neurodmc-")
              .cast<std::string>();
  const experiment::ExperimentContext context{
      &scenario, *out + "/" + entry.key, nullptr, std::nullopt, plots, entry.key};
  experiment::ExperimentResult result;
  {
    // The run is pure C++: other Python threads may go on meanwhile.
    py::gil_scoped_release release;
    result = entry.run(context);
  }
  py::dict answer;
  answer["name"] = result.name;
  answer["folder"] = context.folder;
  answer["summary"] = py::module_::import("json").attr("loads")(result.summary.dump());
  answer["ise_per_cycle"] = py::none();
  if (result.summary.contains("ise_per_cycle")) {
    answer["ise_per_cycle"] =
        py::module_::import("numpy").attr("array")(answer["summary"]["ise_per_cycle"]);
  }
  answer["time_series"] = ReadTimeSeries(context.folder);
  return answer;
}

}  // namespace

void BindRunScenario(py::module_& module) {
  module.def(
      "experiments",
      [] {
        std::vector<std::string> keys;
        for (const experiment::ExperimentEntry& entry : experiment::Experiments()) {
          keys.push_back(entry.key);
        }
        return keys;
      },
      "The experiments run_scenario knows, as summary.json names them.");
  module.def(
      "run_scenario", &RunScenario, py::arg("scenario_file"), py::arg("experiment") = "wb_train",
      py::arg("cycles") = 0, py::arg("out") = py::none(), py::arg("plots") = false,
      "Runs one experiment (neurodmc-experiment's, e.g. 'wb_train' or 'wb-train') on a "
      "scenario file, with `cycles` training cycles (0: the scenario's), writing its CSVs (and "
      "with plots its PNGs) into out/<experiment> (out: a new temporary folder when None).\n"
      "Returns a dict: name, folder, summary (its summary.json object), ise_per_cycle "
      "(cycles × ny array, or None when the experiment has none) and time_series "
      "({csv stem: {column: array}}, e.g. time_series['nn_last_cycle']['y:x_D']).");
}

}  // namespace neurodmc::python
