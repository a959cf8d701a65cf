#include "tools/experiment/experiments.h"

#include <filesystem>
#include <sstream>

#include "learner/fault_injection.h"
#include "learner/weight_file.h"
#include "tools/config/config_node.h"
#include "tools/config/operating_point_reader.h"
#include "tools/experiment/closed_loop.h"
#include "tools/metrics/atomic_file.h"
#include "tools/metrics/axis_label.h"
#include "tools/metrics/csv_file.h"
#include "tools/metrics/figure.h"

namespace neurodmc::experiment {

namespace {

using config::ControllerKind;
using config::Scenario;
using nlohmann::json;

json ToJson(const Eigen::VectorXd& v) {
  return json(std::vector<double>(v.data(), v.data() + v.size()));
}

metrics::SignalNames NamesOf(const config::PlantFile& plant) {
  metrics::SignalNames names;
  for (const auto& s : plant.outputs) names.outputs.push_back(s.name);
  for (const auto& s : plant.inputs) names.inputs.push_back(s.name);
  for (const auto& s : plant.disturbances) names.disturbances.push_back(s.name);
  return names;
}

json SettingsOf(const Scenario& s) {
  const config::LearnerConfig& l = s.learner;
  json settings;
  settings["scenario"] = std::filesystem::path(s.path).filename().string();
  settings["plant"] = s.plant.name;
  settings["sample_time"] = s.plant.sample_time;
  settings["model_horizon"] = BuildModel(s).horizon;
  settings["dmc"] = {{"prediction_horizon", s.dmc.prediction_horizon},
                     {"control_horizon", s.dmc.control_horizon},
                     {"output_weights", ToJson(s.dmc.output_weights)},
                     {"move_suppression", ToJson(s.dmc.move_suppression)}};
  const config::ResolvedLearner r = config::ResolveLearner(s, BuildModel(s));
  settings["learner"] = {
      {"hidden_layers", l.hidden_layers},
      {"bias", l.bias},
      {"initial_weight_scale", l.initial_weight_scale},
      {"weight_seed", l.seed},
      {"update", r.update == learner::LearnerUpdate::kFiltered ? "filtered" : "paper"},
      {"learning_rate", r.learning_rate},
      {"learning_rate_from", r.learning_rate_from},
      {"output_scale", ToJson(r.output_scale)},
      {"output_scale_from", r.output_scale_from},
      {"largest_feedforward", ToJson(r.largest_feedforward)},
      {"delays", r.delays},
      {"delays_from", r.delays_from},
      {"disturbance_scale", ToJson(r.disturbance_scale)},
      {"disturbance_scale_from", r.disturbance_scale_from},
      {"effect_samples", r.effect_samples}};
  settings["training"] = {{"cycle_duration", s.training.cycle_duration},
                          {"cycle_samples", s.SamplesIn(s.training.cycle_duration)},
                          {"steps", s.training.steps},
                          {"disturbance_amplitude", ToJson(s.training.disturbance_amplitude)},
                          {"seed", s.training.seed},
                          {"cycles", s.training.cycles}};
  return settings;
}

plant::SignalSchedule PatternFor(const ExperimentContext& c, std::uint64_t seed) {
  const Scenario& s = *c.scenario;
  if (c.training_pattern && seed == s.training.seed) return *c.training_pattern;
  return plant::MakeTrainingPattern({s.SamplesIn(s.training.cycle_duration), s.training.steps,
                                     s.training.disturbance_amplitude, seed},
                                    s.plant.num_outputs());
}

ClosedLoop MakeLoop(const Scenario& s, const config::PlantFile& plant,
                    const controller::StepResponseModel& model, ControllerKind kind) {
  return ClosedLoop(config::MakePlant(plant), config::BuildController(s, model, kind));
}

std::string Folder(const ExperimentContext& c) {
  std::filesystem::create_directories(c.folder);
  return c.folder;
}

void Tick(const ExperimentContext& c, const std::string& label) {
  if (c.progress) c.progress->Advance(label);
}

// The cost of a baseline in the periodic regime: the second pass of the pattern.
metrics::CycleStats SteadyCycle(ClosedLoop& loop, const plant::SignalSchedule& pattern,
                                metrics::Trace* trace) {
  loop.RunCycle(pattern, false);
  return loop.RunCycle(pattern, false, trace);
}

struct TrainingRun {
  std::vector<metrics::CycleStats> cycles;
  metrics::Trace first, last;
};

TrainingRun Train(const ExperimentContext& c, ClosedLoop& loop,
                  const plant::SignalSchedule& pattern, const std::string& label) {
  TrainingRun run;
  const int cycles = c.scenario->training.cycles;
  for (int cycle = 0; cycle < cycles; ++cycle) {
    metrics::Trace* trace = cycle == 0 ? &run.first : cycle + 1 == cycles ? &run.last : nullptr;
    run.cycles.push_back(loop.RunCycle(pattern, true, trace));
    Tick(c, label + " cycle " + std::to_string(cycle + 1) + "/" + std::to_string(cycles));
  }
  if (cycles == 1) run.last = run.first;
  return run;
}

// A fresh loop that runs one pattern from rest, for comparisons on a test pattern.
metrics::CycleStats RunFromRest(ClosedLoop& loop, const plant::SignalSchedule& pattern,
                                metrics::Trace* trace) {
  loop.plant().Reset();
  loop.controller().Reset();
  return loop.RunCycle(pattern, false, trace);
}

std::string FormatIse(const Eigen::VectorXd& ise) {
  std::ostringstream out;
  out.precision(4);
  out << "[";
  for (Eigen::Index i = 0; i < ise.size(); ++i) out << (i ? ", " : "") << ise(i);
  out << "] (total " << ise.sum() << ")";
  return out.str();
}

// The plant file's units, in the order of NamesOf.
metrics::SignalNames UnitsOf(const config::PlantFile& plant) {
  metrics::SignalNames units;
  for (const auto& s : plant.outputs) units.outputs.push_back(s.unit);
  for (const auto& s : plant.inputs) units.inputs.push_back(s.unit);
  for (const auto& s : plant.disturbances) units.disturbances.push_back(s.unit);
  return units;
}

// "time in the cycle [min]".
std::string TimeLabel(const config::PlantFile& plant) {
  return metrics::WithUnit("time in the cycle", plant.time_unit);
}

// "ISE x_D [(mol%)^2 min]".
std::string IseLabel(const config::PlantFile& plant, int i) {
  return metrics::WithUnit(
      "ISE " + plant.outputs[static_cast<std::size_t>(i)].name,
      metrics::IseUnit(plant.outputs[static_cast<std::size_t>(i)].unit, plant.time_unit));
}

// Panels of each CV over several traces written to CSV files in the folder, then (with
// @p with_disturbance) a panel per disturbance, each axis with the plant file's unit.
metrics::Figure OutputsFigure(const std::string& png, const std::string& title,
                              const config::PlantFile& plant,
                              const std::vector<std::pair<std::string, std::string>>& csv_and_label,
                              const metrics::TraceColumns& columns, bool with_disturbance) {
  const metrics::SignalNames names = NamesOf(plant);
  const metrics::SignalNames units = UnitsOf(plant);
  metrics::Figure figure{png, title, TimeLabel(plant), {}};
  for (std::size_t i = 0; i < names.outputs.size(); ++i) {
    metrics::Panel panel{metrics::WithUnit("Δ" + names.outputs[i], units.outputs[i]), false, {}};
    for (const auto& [csv, label] : csv_and_label) {
      panel.series.push_back({csv, columns.time(), columns.y(static_cast<int>(i)), label});
    }
    panel.series.push_back(
        {csv_and_label.front().first, columns.time(), columns.r(static_cast<int>(i)), "set point"});
    figure.panels.push_back(panel);
  }
  if (with_disturbance) {
    for (std::size_t j = 0; j < names.disturbances.size(); ++j) {
      figure.panels.push_back(
          {metrics::WithUnit("Δ" + names.disturbances[j], units.disturbances[j]),
           false,
           {{csv_and_label.front().first, columns.time(), columns.d(static_cast<int>(j)),
             "disturbance"}}});
    }
  }
  return figure;
}

metrics::TraceColumns ColumnsOf(const Scenario& s) {
  return {s.plant.num_outputs(), s.plant.num_inputs(), s.plant.num_disturbances()};
}

void MaybeRender(const ExperimentContext& c, const metrics::Figure& figure) {
  if (c.plots) metrics::RenderFigure(figure, c.folder);
}

// ISE per cycle as a CSV: cycle, then one column per CV for each named run.
void WriteIsePerCycle(
    const std::string& path, const metrics::SignalNames& names,
    const std::vector<std::pair<std::string, std::vector<Eigen::VectorXd>>>& runs) {
  std::vector<std::string> header{"cycle"};
  for (const auto& [label, _] : runs) {
    for (const std::string& y : names.outputs) header.push_back(label + ":" + y);
  }
  const int cycles = static_cast<int>(runs.front().second.size());
  const int ny = static_cast<int>(names.outputs.size());
  Eigen::MatrixXd rows(cycles, 1 + ny * static_cast<int>(runs.size()));
  for (int k = 0; k < cycles; ++k) {
    rows(k, 0) = k + 1;
    for (std::size_t r = 0; r < runs.size(); ++r) {
      rows.block(k, 1 + ny * static_cast<int>(r), 1, ny) =
          runs[r].second[static_cast<std::size_t>(k)].transpose();
    }
  }
  metrics::WriteTableCsv(header, rows, path);
}

std::vector<Eigen::VectorXd> IseOf(const std::vector<metrics::CycleStats>& cycles) {
  std::vector<Eigen::VectorXd> ise;
  for (const metrics::CycleStats& c : cycles) ise.push_back(c.ise);
  return ise;
}

// Both baselines in their periodic regime, and the network trained on the same pattern;
// writes dmc_alone.csv, ffdmc.csv, nn_first_cycle.csv, nn_last_cycle.csv,
// final_weights.txt and ise_per_cycle.csv with its figure.
struct TrainedAgainstBaselines {
  metrics::CycleStats dmc_alone, feedforward;
  TrainingRun run;
  Eigen::VectorXd lowest_u;  ///< the lowest MVs any of the three loops sent (deviations)
};

TrainedAgainstBaselines TrainAgainstBaselines(const ExperimentContext& c, const std::string& label,
                                              const std::string& ise_png,
                                              const std::string& ise_title) {
  const Scenario& s = *c.scenario;
  const metrics::SignalNames names = NamesOf(s.plant);
  const controller::StepResponseModel model = BuildModel(s);
  const plant::SignalSchedule pattern = PatternFor(c, s.training.seed);
  TrainedAgainstBaselines result;
  ClosedLoop dmc = MakeLoop(s, s.plant, model, ControllerKind::kDmc);
  ClosedLoop ffdmc = MakeLoop(s, s.plant, model, ControllerKind::kFeedforwardDmc);
  metrics::Trace dmc_trace, ff_trace;
  result.dmc_alone = SteadyCycle(dmc, pattern, &dmc_trace);
  result.feedforward = SteadyCycle(ffdmc, pattern, &ff_trace);
  ClosedLoop neural = MakeLoop(s, s.plant, model, ControllerKind::kNeuralDmc);
  result.run = Train(c, neural, pattern, label);
  result.lowest_u = dmc.lowest_u().cwiseMin(ffdmc.lowest_u()).cwiseMin(neural.lowest_u());

  const std::string folder = Folder(c);
  learner::SaveWeights(neural.controller().learner().network(), folder + "/final_weights.txt");
  metrics::WriteTraceCsv(dmc_trace, names, folder + "/dmc_alone.csv");
  metrics::WriteTraceCsv(ff_trace, names, folder + "/ffdmc.csv");
  metrics::WriteTraceCsv(result.run.first, names, folder + "/nn_first_cycle.csv");
  metrics::WriteTraceCsv(result.run.last, names, folder + "/nn_last_cycle.csv");
  const std::vector<Eigen::VectorXd> nn_ise = IseOf(result.run.cycles);
  WriteIsePerCycle(
      folder + "/ise_per_cycle.csv", names,
      {{"nn", nn_ise},
       {"dmc_alone", std::vector<Eigen::VectorXd>(nn_ise.size(), result.dmc_alone.ise)},
       {"ffdmc", std::vector<Eigen::VectorXd>(nn_ise.size(), result.feedforward.ise)}});
  const int ny = s.plant.num_outputs();
  metrics::Figure figure{ise_png, ise_title, "training cycle", {}};
  for (int i = 0; i < ny; ++i) {
    figure.panels.push_back({IseLabel(s.plant, i),
                             true,
                             {{"ise_per_cycle.csv", 1, 2 + i, "DMC + NN (learning)"},
                              {"ise_per_cycle.csv", 1, 2 + ny + i, "DMC alone"},
                              {"ise_per_cycle.csv", 1, 2 + 2 * ny + i, "feedforward DMC"}}});
  }
  MaybeRender(c, figure);
  return result;
}

json IsePerCycleJson(const std::vector<metrics::CycleStats>& cycles) {
  json per_cycle = json::array();
  for (const metrics::CycleStats& stats : cycles) per_cycle.push_back(ToJson(stats.ise));
  return per_cycle;
}

}  // namespace

long TrainingUnits(const Scenario& s) { return s.training.cycles; }
long GeneralizationUnits(const Scenario& s) { return s.training.cycles; }
long FaultUnits(const Scenario& s) {
  return s.training.cycles + static_cast<long>(s.fault_seeds.size());
}
long MismatchUnits(const Scenario& s) { return s.training.cycles; }
long RandomUnits(const Scenario& s) { return s.random ? s.random->cycles : 0; }

ExperimentResult RunTraining(const ExperimentContext& c) {
  const Scenario& s = *c.scenario;
  const metrics::SignalNames names = NamesOf(s.plant);
  const metrics::TraceColumns columns = ColumnsOf(s);
  const TrainedAgainstBaselines trained = TrainAgainstBaselines(
      c, "training", "fig5_ise_per_cycle.png", "Fig. 5: ISE per training cycle");
  const metrics::CycleStats& dmc_alone = trained.dmc_alone;
  const metrics::CycleStats& feedforward = trained.feedforward;
  const TrainingRun& run = trained.run;

  metrics::Figure fig6{"fig6_delta_u_disturbance.png",
                       "Fig. 6: ΔU_d before vs after learning",
                       TimeLabel(s.plant),
                       {}};
  metrics::Figure fig7{
      "fig7_uc_vs_un.png", "Fig. 7: U_c vs U_n after learning", TimeLabel(s.plant), {}};
  for (int j = 0; j < s.plant.num_inputs(); ++j) {
    const std::string mv = names.inputs[static_cast<std::size_t>(j)];
    const std::string unit = s.plant.inputs[static_cast<std::size_t>(j)].unit;
    fig6.panels.push_back(
        {metrics::WithUnit("ΔU_d " + mv, unit),
         false,
         {{"nn_first_cycle.csv", 1, columns.delta_u_disturbance(j), "before (cycle 1)"},
          {"nn_last_cycle.csv", 1, columns.delta_u_disturbance(j), "after (last cycle)"}}});
    fig7.panels.push_back({metrics::WithUnit(mv + " deviation", unit),
                           false,
                           {{"nn_last_cycle.csv", 1, columns.u_dmc(j), "U_c (DMC)"},
                            {"nn_last_cycle.csv", 1, columns.u_network(j), "U_n (network)"}}});
  }
  MaybeRender(c, fig6);
  MaybeRender(c, fig7);
  MaybeRender(c, OutputsFigure("outputs.png", "CVs on the training pattern", s.plant,
                               {{"dmc_alone.csv", "DMC alone"},
                                {"nn_first_cycle.csv", "DMC + NN, cycle 1"},
                                {"nn_last_cycle.csv", "DMC + NN, last cycle"}},
                               columns, true));

  json summary;
  summary["ise_per_cycle"] = IsePerCycleJson(run.cycles);
  summary["dmc_alone_ise"] = ToJson(dmc_alone.ise);
  summary["ffdmc_ise"] = ToJson(feedforward.ise);
  summary["dud_rms_first_cycle"] = ToJson(run.cycles.front().dud_rms);
  // ΔU_d of the DMC alone, the disturbance moves the network is to take over (Fig. 6).
  summary["dud_rms_dmc_alone"] = ToJson(dmc_alone.dud_rms);
  summary["dud_rms_last_cycle"] = ToJson(run.cycles.back().dud_rms);
  summary["cycles"] = s.training.cycles;
  summary["settings"] = SettingsOf(s);
  summary["settings"]["training_pattern"] = c.training_pattern ? "csv" : "random";

  std::ostringstream report;
  report << "## wb-train: learning on a repeated pattern (Figs. 5-7)\n\n"
         << "- DMC alone ISE: " << FormatIse(dmc_alone.ise) << "\n"
         << "- feedforward DMC ISE: " << FormatIse(feedforward.ise) << "\n"
         << "- DMC + NN, cycle 1: " << FormatIse(run.cycles.front().ise) << "\n"
         << "- DMC + NN, cycle " << run.cycles.size() << ": " << FormatIse(run.cycles.back().ise)
         << "\n- RMS of ΔU_d, first → last cycle: " << FormatIse(run.cycles.front().dud_rms)
         << " → " << FormatIse(run.cycles.back().dud_rms) << "\n\n"
         << "![Fig. 5](wb_train/fig5_ise_per_cycle.png)\n![Fig. "
            "6](wb_train/fig6_delta_u_disturbance.png)\n"
         << "![Fig. 7](wb_train/fig7_uc_vs_un.png)\n![CVs](wb_train/outputs.png)\n\n";
  return {"wb_train", summary, report.str()};
}

namespace {

// Trains a network on the training pattern and returns the loop, learning then frozen.
ClosedLoop TrainedLoop(const ExperimentContext& c, const config::PlantFile& plant,
                       const controller::StepResponseModel& model, const std::string& label,
                       TrainingRun* run = nullptr) {
  ClosedLoop loop = MakeLoop(*c.scenario, plant, model, ControllerKind::kNeuralDmc);
  TrainingRun local = Train(c, loop, PatternFor(c, c.scenario->training.seed), label);
  if (run) *run = std::move(local);
  return loop;
}

}  // namespace

ExperimentResult RunGeneralization(const ExperimentContext& c) {
  const Scenario& s = *c.scenario;
  const std::string folder = Folder(c);
  const metrics::SignalNames names = NamesOf(s.plant);
  const controller::StepResponseModel model = BuildModel(s);
  const plant::SignalSchedule test = PatternFor(c, s.generalization_seed);

  ClosedLoop neural = TrainedLoop(c, s.plant, model, "generalization: training");
  ClosedLoop dmc = MakeLoop(s, s.plant, model, ControllerKind::kDmc);
  ClosedLoop feedforward = MakeLoop(s, s.plant, model, ControllerKind::kFeedforwardDmc);
  metrics::Trace dmc_trace, nn_trace;
  const metrics::CycleStats dmc_alone = RunFromRest(dmc, test, &dmc_trace);
  const metrics::CycleStats nn = RunFromRest(neural, test, &nn_trace);
  // The yardstick of the network's feedforward: feedforward DMC on the same unseen pattern.
  const metrics::CycleStats ffdmc = RunFromRest(feedforward, test, nullptr);
  metrics::WriteTraceCsv(dmc_trace, names, folder + "/fig8a_dmc_alone.csv");
  metrics::WriteTraceCsv(nn_trace, names, folder + "/fig8b_trained_nn.csv");
  MaybeRender(
      c, OutputsFigure(
             "fig8ab_generalization.png",
             "Figs. 8a-b: an unseen pattern, DMC alone vs the trained network", s.plant,
             {{"fig8a_dmc_alone.csv", "DMC alone"}, {"fig8b_trained_nn.csv", "trained DMC + NN"}},
             ColumnsOf(s), true));
  json summary;
  summary["dmc_alone_ise"] = ToJson(dmc_alone.ise);
  summary["nn_ise"] = ToJson(nn.ise);
  summary["ffdmc_ise"] = ToJson(ffdmc.ise);
  summary["test_seed"] = s.generalization_seed;
  summary["learning_during_test"] = false;
  summary["settings"] = SettingsOf(s);
  std::ostringstream report;
  report << "## wb-generalize: an unseen pattern (Figs. 8a-b)\n\n"
         << "Trained on seed " << s.training.seed << ", tested from rest with learning off on seed "
         << s.generalization_seed << ".\n\n- DMC alone ISE: " << FormatIse(dmc_alone.ise)
         << "\n- trained DMC + NN ISE: " << FormatIse(nn.ise)
         << "\n- feedforward DMC ISE (the yardstick): " << FormatIse(ffdmc.ise) << "\n\n"
         << "![Figs. 8a-b](wb_generalize/fig8ab_generalization.png)\n\n";
  return {"wb_generalize", summary, report.str()};
}

ExperimentResult RunFault(const ExperimentContext& c) {
  const Scenario& s = *c.scenario;
  const std::string folder = Folder(c);
  const metrics::SignalNames names = NamesOf(s.plant);
  if (s.fault_seeds.empty()) {
    throw config::ConfigError(s.path, "experiments.fault", "missing (wb-fault needs it)");
  }
  const controller::StepResponseModel model = BuildModel(s);
  const plant::SignalSchedule test = PatternFor(c, s.generalization_seed);

  ClosedLoop neural = TrainedLoop(c, s.plant, model, "fault: training");
  ClosedLoop dmc = MakeLoop(s, s.plant, model, ControllerKind::kDmc);
  metrics::Trace dmc_trace, nn_trace, damaged_trace;
  const metrics::CycleStats dmc_alone = RunFromRest(dmc, test, &dmc_trace);
  const metrics::CycleStats nn = RunFromRest(neural, test, &nn_trace);
  const learner::Mlp trained = neural.controller().learner().network();

  json damaged = json::array();
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(s.plant.num_outputs());
  int zeroed = 0;
  for (std::size_t i = 0; i < s.fault_seeds.size(); ++i) {
    learner::Mlp& network = neural.controller().mutable_learner().mutable_network();
    network = trained;
    zeroed = learner::ZeroRandomWeights(&network, s.fault_fraction, s.fault_seeds[i]);
    const metrics::CycleStats stats = RunFromRest(neural, test, i == 0 ? &damaged_trace : nullptr);
    damaged.push_back(ToJson(stats.ise));
    mean += stats.ise / static_cast<double>(s.fault_seeds.size());
    Tick(c, "fault: damage seed " + std::to_string(i + 1));
  }
  metrics::WriteTraceCsv(dmc_trace, names, folder + "/dmc_alone.csv");
  metrics::WriteTraceCsv(nn_trace, names, folder + "/trained_nn.csv");
  metrics::WriteTraceCsv(damaged_trace, names, folder + "/fig8c_damaged_nn.csv");
  MaybeRender(c,
              OutputsFigure("fig8c_fault.png", "Fig. 8c: half of the weights set to zero", s.plant,
                            {{"dmc_alone.csv", "DMC alone"},
                             {"trained_nn.csv", "trained DMC + NN"},
                             {"fig8c_damaged_nn.csv", "damaged DMC + NN (first seed)"}},
                            ColumnsOf(s), false));
  json summary;
  summary["dmc_alone_ise"] = ToJson(dmc_alone.ise);
  summary["nn_ise"] = ToJson(nn.ise);
  summary["damaged_nn_ise"] = damaged;
  summary["damaged_nn_mean_ise"] = ToJson(mean);
  summary["damaged_fraction"] = s.fault_fraction;
  summary["damaged_weights"] = zeroed;
  summary["damage_seeds"] = s.fault_seeds;
  summary["settings"] = SettingsOf(s);
  std::ostringstream report;
  report << "## wb-fault: damaged weights (Fig. 8c)\n\n"
         << zeroed << " of " << trained.num_weights() << " weights zeroed, over "
         << s.fault_seeds.size()
         << " damage seeds.\n\n- DMC alone ISE: " << FormatIse(dmc_alone.ise)
         << "\n- trained DMC + NN ISE: " << FormatIse(nn.ise)
         << "\n- damaged DMC + NN, mean ISE: " << FormatIse(mean) << "\n\n"
         << "![Fig. 8c](wb_fault/fig8c_fault.png)\n\n";
  return {"wb_fault", summary, report.str()};
}

ExperimentResult RunMismatch(const ExperimentContext& c) {
  const Scenario& s = *c.scenario;
  if (!s.mismatch_plant) {
    throw config::ConfigError(s.path, "experiments.mismatch", "missing (wb-mismatch needs it)");
  }
  const std::string folder = Folder(c);
  const metrics::SignalNames names = NamesOf(s.plant);
  const controller::StepResponseModel model = BuildModel(s);  // the model stays Eq. 14
  const plant::SignalSchedule test = PatternFor(c, s.generalization_seed);
  const config::PlantFile& real = *s.mismatch_plant;

  ClosedLoop neural = TrainedLoop(c, real, model, "mismatch: training");
  ClosedLoop dmc = MakeLoop(s, real, model, ControllerKind::kDmc);
  ClosedLoop ffdmc = MakeLoop(s, real, model, ControllerKind::kFeedforwardDmc);
  metrics::Trace dmc_trace, nn_trace, ff_trace;
  const metrics::CycleStats dmc_alone = RunFromRest(dmc, test, &dmc_trace);
  const metrics::CycleStats nn = RunFromRest(neural, test, &nn_trace);
  const metrics::CycleStats feedforward = RunFromRest(ffdmc, test, &ff_trace);
  metrics::WriteTraceCsv(dmc_trace, names, folder + "/fig8d_dmc_alone.csv");
  metrics::WriteTraceCsv(nn_trace, names, folder + "/fig8e_trained_nn.csv");
  metrics::WriteTraceCsv(ff_trace, names, folder + "/fig8f_ffdmc.csv");
  MaybeRender(
      c, OutputsFigure("fig8def_mismatch.png",
                       "Figs. 8d-f: process/model mismatch (plant Eq. 15, model Eq. 14)", s.plant,
                       {{"fig8d_dmc_alone.csv", "DMC alone"},
                        {"fig8e_trained_nn.csv", "trained DMC + NN"},
                        {"fig8f_ffdmc.csv", "feedforward DMC"}},
                       ColumnsOf(s), false));
  json summary;
  summary["dmc_alone_ise"] = ToJson(dmc_alone.ise);
  summary["nn_ise"] = ToJson(nn.ise);
  summary["ffdmc_ise"] = ToJson(feedforward.ise);
  summary["plant"] = real.name;
  summary["settings"] = SettingsOf(s);
  std::ostringstream report;
  report << "## wb-mismatch: process/model mismatch (Figs. 8d-f)\n\n"
         << "Plant " << real.name << ", model " << s.plant.name
         << "; the network was trained on the mismatched plant; test pattern seed "
         << s.generalization_seed << ".\n\n- DMC alone ISE: " << FormatIse(dmc_alone.ise)
         << "\n- trained DMC + NN ISE: " << FormatIse(nn.ise)
         << "\n- feedforward DMC ISE: " << FormatIse(feedforward.ise) << "\n\n"
         << "![Figs. 8d-f](wb_mismatch/fig8def_mismatch.png)\n\n";
  return {"wb_mismatch", summary, report.str()};
}

ExperimentResult RunRandom(const ExperimentContext& c) {
  const Scenario& s = *c.scenario;
  if (!s.random) throw config::ConfigError(s.path, "experiments.random", "missing");
  const config::RandomConfig& r = *s.random;
  const std::string folder = Folder(c);
  const metrics::SignalNames names = NamesOf(s.plant);
  const controller::StepResponseModel model = BuildModel(s);
  const plant::RandomCycleSpec spec{s.SamplesIn(r.cycle_duration), r.steps, r.disturbance_amplitude,
                                    r.setpoint_amplitude, r.seed};

  ClosedLoop neural = MakeLoop(s, s.plant, model, ControllerKind::kNeuralDmc);
  ClosedLoop dmc = MakeLoop(s, s.plant, model, ControllerKind::kDmc);
  std::vector<Eigen::VectorXd> nn_ise, dmc_ise;
  Eigen::MatrixXd ratios(r.cycles, 2);
  json nn_json = json::array(), dmc_json = json::array(), ratio_json = json::array();
  for (int cycle = 0; cycle < r.cycles; ++cycle) {
    const plant::SignalSchedule schedule = plant::MakeRandomCycle(spec, cycle);
    nn_ise.push_back(neural.RunCycle(schedule, true).ise);
    dmc_ise.push_back(dmc.RunCycle(schedule, false).ise);
    const double ratio = nn_ise.back().sum() / dmc_ise.back().sum();
    ratios.row(cycle) << cycle + 1, ratio;
    nn_json.push_back(ToJson(nn_ise.back()));
    dmc_json.push_back(ToJson(dmc_ise.back()));
    ratio_json.push_back(ratio);
    Tick(c, "random: cycle " + std::to_string(cycle + 1) + "/" + std::to_string(r.cycles));
  }
  WriteIsePerCycle(folder + "/ise_per_cycle.csv", names, {{"nn", nn_ise}, {"dmc_alone", dmc_ise}});
  metrics::WriteTableCsv({"cycle", "nn_over_dmc_alone"}, ratios, folder + "/ratio_per_cycle.csv");
  const int ny = s.plant.num_outputs();
  metrics::Figure fig9{
      "fig9_random_patterns.png", "Fig. 9: ISE per 320-min cycle of random steps", "cycle", {}};
  for (int i = 0; i < ny; ++i) {
    fig9.panels.push_back({IseLabel(s.plant, i),
                           true,
                           {{"ise_per_cycle.csv", 1, 2 + i, "DMC + NN (learning)"},
                            {"ise_per_cycle.csv", 1, 2 + ny + i, "DMC alone"}}});
  }
  fig9.panels.push_back({"ISE ratio NN / DMC", false, {{"ratio_per_cycle.csv", 1, 2, "ratio"}}});
  MaybeRender(c, fig9);

  json summary;
  summary["ise_per_cycle"] = nn_json;
  summary["dmc_alone_ise_per_cycle"] = dmc_json;
  summary["ratio_per_cycle"] = ratio_json;
  summary["cycles"] = r.cycles;
  summary["settings"] = SettingsOf(s);
  summary["settings"]["random"] = {{"cycle_duration", r.cycle_duration},
                                   {"cycle_samples", spec.num_samples},
                                   {"steps", r.steps},
                                   {"disturbance_amplitude", ToJson(r.disturbance_amplitude)},
                                   {"setpoint_amplitude", ToJson(r.setpoint_amplitude)},
                                   {"seed", r.seed}};
  std::ostringstream report;
  report.precision(3);
  report << "## wb-random: random set points and disturbances (Fig. 9)\n\n"
         << "ISE ratio DMC + NN / DMC alone on the same random cycle: cycle 1 " << ratios(0, 1)
         << ", cycle " << r.cycles << " " << ratios(r.cycles - 1, 1) << ".\n\n"
         << "![Fig. 9](wb_random/fig9_random_patterns.png)\n\n";
  return {"wb_random", summary, report.str()};
}

ExperimentResult RunWilliamsOtto(const ExperimentContext& c) {
  const Scenario& s = *c.scenario;
  const std::string result_name = c.name.empty() ? "wo" : c.name;
  const metrics::SignalNames names = NamesOf(s.plant);
  const TrainedAgainstBaselines trained =  // the model is a step test on the plant
      TrainAgainstBaselines(c, "williams-otto: training", "ise_per_cycle.png",
                            "Williams-Otto: ISE per training cycle");
  const metrics::CycleStats& dmc_alone = trained.dmc_alone;
  const metrics::CycleStats& feedforward = trained.feedforward;
  const TrainingRun& run = trained.run;

  MaybeRender(
      c, OutputsFigure("fig10_williams_otto.png",
                       "Fig. 10: Williams-Otto, DMC vs feedforward DMC vs trained network", s.plant,
                       {{"dmc_alone.csv", "DMC alone"},
                        {"ffdmc.csv", "feedforward DMC"},
                        {"nn_last_cycle.csv", "trained DMC + NN"}},
                       ColumnsOf(s), true));

  json summary;
  summary["dmc_alone_ise"] = ToJson(dmc_alone.ise);
  summary["ffdmc_ise"] = ToJson(feedforward.ise);
  summary["nn_ise"] = ToJson(run.cycles.back().ise);
  summary["ise_per_cycle"] = IsePerCycleJson(run.cycles);
  summary["settings"] = SettingsOf(s);
  // Absolute: a feed can never be negative, whatever the disturbance asks.
  summary["lowest_inputs"] =
      ToJson(config::SteadyStateOperatingPoint(s.plant).inputs + trained.lowest_u);
  std::ostringstream report;
  report << "## " << result_name << ": Williams-Otto reactor (Fig. 10), F_b within ±"
         << s.training.disturbance_amplitude.maxCoeff() << " kg/s\n\n"
         << "Model from a unit-step test of the nonlinear plant; NN ISE is the last of "
         << run.cycles.size()
         << " training cycles.\n\n- DMC alone ISE: " << FormatIse(dmc_alone.ise)
         << "\n- feedforward DMC ISE: " << FormatIse(feedforward.ise)
         << "\n- trained DMC + NN ISE: " << FormatIse(run.cycles.back().ise) << "\n\n"
         << "- lowest F_a sent: " << summary["lowest_inputs"][0].get<double>() << " kg/s\n\n"
         << "![Fig. 10](" << result_name << "/fig10_williams_otto.png)\n![ISE](" << result_name
         << "/ise_per_cycle.png)\n\n";
  return {result_name, summary, report.str()};
}

}  // namespace neurodmc::experiment
