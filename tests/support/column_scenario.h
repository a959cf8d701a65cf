#pragma once

// Wood-Berry's shape as a scenario's plant part, for the tests of what reads only that part:
// two CVs (x_d, x_b in mol%), two MVs (R, S in lb/min), one disturbance (F), 1-min samples,
// at the column's steady state. Scenario is config::PlantScenario or config::Scenario.

namespace neurodmc::testing {

template <class Scenario>
Scenario ColumnScenario() {
  Scenario scenario;
  scenario.plant.name = "column";
  scenario.plant.time_unit = "min";
  scenario.plant.sample_time = 1.0;
  scenario.plant.outputs = {{"x_d", "mol%", 96.25}, {"x_b", "mol%", 0.5}};
  scenario.plant.inputs = {{"R", "lb/min", 1.95}, {"S", "lb/min", 1.71}};
  scenario.plant.disturbances = {{"F", "lb/min", 2.45}};
  return scenario;
}

}  // namespace neurodmc::testing
