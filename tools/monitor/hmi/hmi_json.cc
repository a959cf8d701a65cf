#include "tools/monitor/hmi/hmi_json.h"

#include <cmath>

namespace neurodmc::monitor::hmi {

Json VectorJson(const Eigen::VectorXd& v) {
  if (v.size() == 0) return nullptr;
  Json out = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (std::isfinite(v[i])) {
      out.push_back(v[i]);
    } else {
      out.push_back(nullptr);
    }
  }
  return out;
}

Json SampleJson(const JoinedSample& s) {
  return {{"seq", s.sequence_number},
          {"t", std::isfinite(s.sample_time) ? Json(s.sample_time) : Json(nullptr)},
          {"y", VectorJson(s.y)},
          {"r", VectorJson(s.r)},
          {"d", VectorJson(s.d)},
          {"u", VectorJson(s.u)},
          {"u_dmc", VectorJson(s.u_dmc)},
          {"u_network", VectorJson(s.u_network)},
          {"dud", VectorJson(s.delta_u_disturbance)},
          {"accepted", s.accepted},
          {"in_ise", s.in_ise}};
}

Json CycleJson(const CycleResult& c) {
  return {{"cycle", c.cycle},
          {"first_seq", c.first_sequence},
          {"ise", VectorJson(c.stats.ise)},
          {"ise_total", c.stats.ise.sum()}};
}

Json StatusJson(const LoopSnapshot& s) {
  const LoopCounters& n = s.counters;
  const LatestValues& v = s.latest;
  return {{"loop_id", s.loop_id},
          {"samples", n.samples},
          {"joined", n.joined},
          {"in_ise", n.in_ise},
          {"rejected", n.rejected},
          {"late", n.late},
          {"held", n.held},
          {"overridden", n.overridden},
          {"not_accepted", n.not_accepted},
          {"guarded", n.guarded},
          {"rollbacks", n.rollbacks},
          {"cycles", s.cycles},
          {"pending", s.pending},
          {"controllers", s.controllers},
          {"run_ended", s.run_ended},
          {"have_status", v.have_status},
          {"learning", v.learning},
          {"auto_mode", v.auto_mode},
          {"learning_paused", v.learning_paused},
          {"learning_warnings", v.learning_warnings},
          {"last_seq", v.sequence_number ? Json(*v.sequence_number) : Json(nullptr)},
          {"t", v.sample_time},
          {"setpoint", VectorJson(v.r)}};
}

Json LoopMetaJson(const std::string& loop_id, const LogMeta& meta,
                  const std::vector<ReferenceCycle>& dmc_alone, const SignalLimits& limits) {
  Json reference = Json::array();
  for (const ReferenceCycle& c : dmc_alone)
    reference.push_back({{"cycle", c.cycle}, {"ise", VectorJson(c.ise)}});
  return {{"loop_id", loop_id},
          {"domain", meta.domain},
          {"outputs", meta.names.outputs},
          {"inputs", meta.names.inputs},
          {"disturbances", meta.names.disturbances},
          {"units",
           {{"outputs", meta.units.outputs},
            {"inputs", meta.units.inputs},
            {"disturbances", meta.units.disturbances}}},
          {"time_unit", meta.time_unit},
          {"sample_time", meta.shape.sample_time},
          {"cycle_samples", meta.shape.cycle_samples},
          {"dmc_alone", reference},
          {"limits",
           {{"y_min", VectorJson(limits.y_min)},
            {"y_max", VectorJson(limits.y_max)},
            {"u_min", VectorJson(limits.u_min)},
            {"u_max", VectorJson(limits.u_max)}}}};
}

}  // namespace neurodmc::monitor::hmi
