#include "plant/app/run_schedule.h"

#include "tools/config/config_node.h"

namespace neurodmc::plant {

PatternKind ParsePatternKind(const std::string& name) {
  if (name == "training") return PatternKind::kTraining;
  if (name == "generalization") return PatternKind::kGeneralization;
  if (name == "random") return PatternKind::kRandom;
  if (name == "csv") return PatternKind::kCsv;
  if (name == "hold") return PatternKind::kHold;
  throw config::ConfigError(
      "--pattern", "",
      "unknown pattern '" + name + "' (expected training, generalization, random, csv or hold)");
}

RunSchedule::RunSchedule(const config::PlantScenario& s, PatternKind kind,
                         const std::string& csv_path)
    : kind_(kind) {
  const int ny = s.plant.num_outputs();
  switch (kind) {
    case PatternKind::kTraining:
    case PatternKind::kGeneralization:
      current_ = MakeTrainingPattern(
          {s.SamplesIn(s.training.cycle_duration), s.training.steps,
           s.training.disturbance_amplitude,
           kind == PatternKind::kTraining ? s.training.seed : s.generalization_seed},
          ny);
      break;
    case PatternKind::kRandom:
      if (!s.random) throw config::ConfigError(s.path, "experiments.random", "missing");
      random_ = RandomCycleSpec{s.SamplesIn(s.random->cycle_duration), s.random->steps,
                                s.random->disturbance_amplitude, s.random->setpoint_amplitude,
                                s.random->seed};
      current_ = MakeRandomCycle(*random_, 0);
      current_cycle_ = 0;
      break;
    case PatternKind::kCsv:
      if (csv_path.empty()) throw config::ConfigError("--pattern-csv", "", "csv needs a file");
      try {
        current_ = ReadPatternCsv(csv_path, s.plant.sample_time, s.plant.num_disturbances(), ny);
      } catch (const std::runtime_error& e) {
        // Its message starts with the file and the line already.
        throw config::ConfigError("--pattern-csv", "", e.what());
      }
      break;
    case PatternKind::kHold: {  // a training cycle's length of zero deviations
      const int samples = s.SamplesIn(s.training.cycle_duration);
      current_.disturbance = Eigen::MatrixXd::Zero(samples, s.plant.num_disturbances());
      current_.setpoint = Eigen::MatrixXd::Zero(samples, ny);
      break;
    }
  }
  cycle_samples_ = current_.num_samples();
}

const SignalSchedule& RunSchedule::Cycle(int cycle) {
  if (kind_ == PatternKind::kRandom && cycle != current_cycle_) {
    current_ = MakeRandomCycle(*random_, cycle);
    current_cycle_ = cycle;
  }
  return current_;
}

}  // namespace neurodmc::plant
