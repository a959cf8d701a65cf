#include "tools/config/file_schemas.h"

namespace neurodmc::config {
namespace {

// The keys shared by the training pattern and the random pattern of experiments.
std::vector<KeySpec> StepPatternKeys() {
  return {
      {"cycle_duration", "number > 0", "plant time", "required", "the length of one cycle", {}},
      {"steps",
       "integer > 0",
       "",
       "required",
       "steps of the disturbance per cycle, at random instants; at most the samples in a cycle",
       {}},
      {"disturbance_amplitude",
       "list of numbers ≥ 0, one per disturbance",
       "disturbance units",
       "required",
       "each level is drawn uniformly from ±amplitude around the steady state",
       {}},
      {"seed", "integer ≥ 0", "", "required", "the pattern's random seed", {}},
      {"cycles", "integer > 0", "", "required", "how many cycles a run has", {}},
  };
}

KeySpec MakeScenarioSchema() {
  std::vector<KeySpec> random_keys = StepPatternKeys();
  random_keys.push_back({"setpoint_amplitude",
                         "list of numbers ≥ 0, one per output",
                         "CV units",
                         "required",
                         "the set points' steps are drawn from ±amplitude",
                         {}});
  return {"Scenario file",
          "map",
          "",
          "",
          "A scenario (tools/scenarios/*.yaml): the plant, the DMC's model and tuning, the "
          "network, and the experiments. Paths are relative to the file. Indices (the order of "
          "outputs, inputs and disturbances) are those of the plant file, from the first.",
          {
              {"plant", "path", "", "required", "the plant file (plant/models/*.yaml)", {}},
              {"operating_point",
               "map",
               "",
               "the plant's steady state",
               "the values the controller's deviations are taken from",
               {
                   {"outputs",
                    "list of numbers, one per output, or `capture`",
                    "CV units",
                    "steady state",
                    "`capture`: the first measurement",
                    {}},
                   {"inputs",
                    "list of numbers, one per input, or `capture`",
                    "MV units",
                    "steady state",
                    "`capture`: the first applied-MV readback (the plant must send it)",
                    {}},
                   {"disturbances",
                    "list of numbers, one per disturbance, or `capture`",
                    "disturbance units",
                    "steady state",
                    "`capture`: the first disturbance sample",
                    {}},
               }},
              {"model",
               "map",
               "",
               "required",
               "the DMC's step-response model",
               {
                   {"source",
                    "`transfer_functions`, `step_test` or `csv`",
                    "",
                    "required",
                    "where the step responses come from",
                    {}},
                   {"file",
                    "path",
                    "",
                    "required for transfer_functions and csv",
                    "a plant file with transfer functions, or a step-response CSV "
                    "(columns yI:uJ, yI:dJ)",
                    {}},
                   {"horizon",
                    "integer > 0",
                    "samples",
                    "required for transfer_functions and step_test",
                    "how many step-response coefficients; at least prediction_horizon",
                    {}},
                   {"step",
                    "list of non-zero numbers, one per input then per disturbance",
                    "input and disturbance units",
                    "required for step_test",
                    "the size of each simulated step",
                    {}},
               }},
              {"dmc",
               "map",
               "",
               "required",
               "the DMC tuning (Lee & Park 1992, Eq. 5)",
               {
                   {"prediction_horizon", "integer > 0", "samples", "required", "P", {}},
                   {"control_horizon",
                    "integer > 0, ≤ prediction_horizon",
                    "samples",
                    "required",
                    "N",
                    {}},
                   {"output_weights",
                    "list of numbers > 0, one per output",
                    "",
                    "required",
                    "Γ, the weight of each CV's error",
                    {}},
                   {"move_suppression",
                    "list of numbers ≥ 0, one per input",
                    "",
                    "required",
                    "Λ, the weight of each MV's moves",
                    {}},
               }},
              {"learner",
               "map",
               "",
               "none: DMC alone",
               "the network in parallel with the DMC, learning the feedforward online",
               {
                   {"hidden_layers",
                    "list of integers > 0",
                    "neurons",
                    "required",
                    "the size of each hidden layer ([10]: the 4-10-2 network of Fig. 3)",
                    {}},
                   {"bias", "true or false", "", "false", "whether the neurons have biases", {}},
                   {"initial_weight_scale",
                    "number ≥ 0",
                    "",
                    "required",
                    "initial weights are drawn uniformly from ±scale",
                    {}},
                   {"seed", "integer ≥ 0", "", "required", "the initial weights' random seed", {}},
                   {"learning_rate", "number ≥ 0", "", "required", "η of the back-propagation", {}},
                   {"output_scale",
                    "list of numbers > 0, one per input",
                    "MV units",
                    "required",
                    "the MV move per unit of the network's tanh output",
                    {}},
                   {"delays",
                    "list of integers ≥ 0, strictly rising",
                    "samples",
                    "required",
                    "the network's inputs are D(k - n) for each n here",
                    {}},
                   {"disturbance_scale",
                    "list of numbers > 0, one per disturbance",
                    "disturbance units",
                    "required",
                    "the network's inputs are D / scale",
                    {}},
               }},
              {"experiments",
               "map",
               "",
               "none: no experiment or run pattern",
               "the run patterns of the plant and of neurodmc-experiment",
               {
                   {"training", "map", "", "required", "the training pattern (Fig. 4a)",
                    StepPatternKeys()},
                   {"generalization",
                    "map",
                    "",
                    "required",
                    "a pattern like training's from another seed (Fig. 4b)",
                    {{"seed", "integer ≥ 0", "", "required", "its random seed", {}}}},
                   {"fault",
                    "map",
                    "",
                    "none: wb-fault cannot run",
                    "damaged networks (Fig. 8c)",
                    {
                        {"fraction",
                         "number in [0, 1]",
                         "",
                         "required",
                         "the fraction of the weights set to zero",
                         {}},
                        {"seeds",
                         "list of integers ≥ 0",
                         "",
                         "required",
                         "one damaged network per seed",
                         {}},
                    }},
                   {"mismatch",
                    "map",
                    "",
                    "none: wb-mismatch cannot run",
                    "a plant that differs from the model (Figs. 8d-f)",
                    {{"plant",
                      "path",
                      "",
                      "required",
                      "that plant's file; the same sizes and sample time",
                      {}}}},
                   {"random", "map", "", "none: wb-random cannot run",
                    "random set points and disturbances together (Fig. 9)", random_keys},
               }},
          }};
}

KeySpec MakePlantFileSchema() {
  const std::vector<KeySpec> signal_keys{
      {"name", "string", "", "required", "its name in logs, plots and the monitor", {}},
      {"unit", "string", "", "none", "its unit in plots and the monitor", {}},
      {"steady_state",
       "number",
       "its unit",
       "0 (inputs and disturbances of williams_otto: required)",
       "its operating value; a williams_otto plant computes its outputs' own",
       {}},
  };
  return {
      "Plant file",
      "map",
      "",
      "",
      "A plant (plant/models/*.yaml): its signals and either its transfer functions or the "
      "Williams-Otto reactor's parameters.",
      {
          {"name", "string", "", "required", "the plant's name", {}},
          {"type",
           "`transfer_function_matrix` or `williams_otto`",
           "",
           "required",
           "which simulator",
           {}},
          {"time_unit", "string", "", "none", "the unit of every time in the file", {}},
          {"sample_time", "number > 0", "time_unit", "required", "the sample time", {}},
          {"outputs", "list of maps", "", "required", "the CVs, at least one", signal_keys},
          {"inputs", "list of maps", "", "required", "the MVs, at least one", signal_keys},
          {"disturbances", "list of maps", "", "none", "the measured disturbances", signal_keys},
          {"transfer_functions",
           "list of rows of [gain, time_constant, dead_time]",
           "time_unit for the times",
           "required for transfer_function_matrix",
           "one row per output, one entry per input then per disturbance",
           {}},
          {"parameters",
           "map",
           "",
           "the paper's values",
           "williams_otto: the reactor",
           {
               {"density", "number > 0", "kg/m3", "800.9", "", {}},
               {"volume", "number > 0", "m3", "2.63", "", {}},
           }},
          {"solver",
           "map",
           "",
           "the defaults below",
           "williams_otto: CVODE's tolerances",
           {
               {"relative_tolerance", "number > 0", "", "1e-8", "", {}},
               {"absolute_tolerance", "number > 0", "", "1e-12", "", {}},
           }},
      }};
}

}  // namespace

const KeySpec& ScenarioSchema() {
  static const KeySpec kSchema = MakeScenarioSchema();
  return kSchema;
}

const KeySpec& PlantFileSchema() {
  static const KeySpec kSchema = MakePlantFileSchema();
  return kSchema;
}

std::string ConfigKeyReference() {
  return "# Configuration keys\n\n"
         "Generated from the schemas in tools/config/file_schemas.cc by "
         "`neurodmc-config-keys --out tools/config/KEYS.md`; do not edit by hand. Every "
         "process refuses a key that is not here (exit code 2), naming it and the nearest "
         "known key.\n\n" +
         KeyReferenceMarkdown(ScenarioSchema()) + "\n" + KeyReferenceMarkdown(PlantFileSchema());
}

}  // namespace neurodmc::config
