#pragma once

// The web page's JSON: what the server sends of a loop's samples, cycles, status and shape.
// Numbers are written in their shortest round-trip form, so the page's value is the log's
// double exactly; a NaN or ±∞ (not JSON) is null, as is a vector whose topic did not come.

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <vector>

#include "tools/monitor/dmc_alone_reference.h"
#include "tools/monitor/log_meta.h"
#include "tools/monitor/loop_view.h"
#include "tools/monitor/monitor.h"

namespace neurodmc::monitor::hmi {

using Json = nlohmann::json;

/// [v0, v1, …] with non-finite entries null; null when @p v is empty.
Json VectorJson(const Eigen::VectorXd& v);

/// {"seq", "t", "y", "r", "d", "u", "u_dmc", "u_network", "dud" (ΔU_d), "accepted", "in_ise"}
Json SampleJson(const JoinedSample& s);

/// {"cycle", "first_seq", "ise" (per CV), "ise_total"}
Json CycleJson(const CycleResult& c);

/// The loop's live status: {"loop_id", "samples", "joined", "in_ise", "rejected", "late",
/// "held", "overridden", "not_accepted", "guarded", "rollbacks", "cycles", "pending",
/// "controllers", "run_ended", "have_status", "learning", "auto_mode", "learning_paused",
/// "learning_warnings", "last_seq", "t", "setpoint"}.
Json StatusJson(const LoopSnapshot& s);

/// The limits a scenario gives the controller (absolute, as on the wire; controller/LIMITS.md),
/// to draw on the trends. Each vector has one entry per CV or MV, or is empty (none); an
/// infinite entry is no limit there.
struct SignalLimits {
  Eigen::VectorXd y_min, y_max;  ///< per CV (soft)
  Eigen::VectorXd u_min, u_max;  ///< per MV (hard)
};

/// What the page needs to draw a loop: {"loop_id", "domain", "outputs", "inputs",
/// "disturbances" (names), "units" {"outputs", "inputs", "disturbances"}, "time_unit",
/// "sample_time", "cycle_samples", "dmc_alone" ([{"cycle", "ise"}], empty: none), "limits"
/// {"y_min", "y_max", "u_min", "u_max"} (null where none)}.
Json LoopMetaJson(const std::string& loop_id, const LogMeta& meta,
                  const std::vector<ReferenceCycle>& dmc_alone, const SignalLimits& limits = {});

}  // namespace neurodmc::monitor::hmi
