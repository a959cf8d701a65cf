#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <variant>

#include "idl/types.h"

namespace neurodmc::monitor {

/// The ISE of one complete cycle of one loop, as the monitor computed it.
struct CycleRecord {
  std::string loop_id;
  std::uint64_t cycle = 0;           ///< 1-based: sequence 0 is the first sample of cycle 1
  std::uint64_t first_sequence = 0;  ///< (cycle − 1) · cycle_samples
  int samples = 0;
  Eigen::VectorXd ise;      ///< per CV (CycleAccumulator)
  Eigen::VectorXd dud_rms;  ///< per MV: RMS of ΔU_d over the cycle

  bool operator==(const CycleRecord& o) const {
    return loop_id == o.loop_id && cycle == o.cycle && first_sequence == o.first_sequence &&
           samples == o.samples && ise.size() == o.ise.size() && ise == o.ise &&
           dud_rms.size() == o.dud_rms.size() && dud_rms == o.dud_rms;
  }
};

/// A row of the meta table, written through the queue (e.g. when the run ends).
struct MetaRecord {
  std::string key;
  std::string value;

  bool operator==(const MetaRecord& o) const { return key == o.key && value == o.value; }
};

/// Everything a sample log holds: the five topics of a loop as they came off the wire, the
/// ISE per cycle, and meta rows.
using LogItem =
    std::variant<neurodmc::Measurement, neurodmc::Disturbance, neurodmc::SetPoint,
                 neurodmc::ControlAction, neurodmc::ControllerStatus, CycleRecord, MetaRecord>;

/// One item with its place in the log.
struct LogRecord {
  std::uint64_t rx = 0;      ///< arrival order at the monitor, across all topics (from 1)
  double received_at = 0.0;  ///< wall clock (Unix seconds) when the monitor got it
  LogItem item;
};

}  // namespace neurodmc::monitor
