#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "tools/metrics/trace.h"

namespace neurodmc::metrics {

/// Names of the plant's signals, for CSV headers and plot labels.
struct SignalNames {
  std::vector<std::string> outputs, inputs, disturbances;
};

/// Column numbers (1-based) of a trace CSV written by WriteTraceCsv.
struct TraceColumns {
  int ny, nu, nd;
  int time() const { return 1; }
  int y(int i) const { return 2 + i; }
  int r(int i) const { return 2 + ny + i; }
  int d(int i) const { return 2 + 2 * ny + i; }
  int u(int i) const { return 2 + 2 * ny + nd + i; }
  int u_dmc(int i) const { return u(0) + nu + i; }
  int u_network(int i) const { return u(0) + 2 * nu + i; }
  int delta_u_model(int i) const { return u(0) + 3 * nu + i; }
  int delta_u_disturbance(int i) const { return u(0) + 4 * nu + i; }
};

/// Writes a trace as CSV (atomically: a temporary file, then a rename).
void WriteTraceCsv(const Trace& trace, const SignalNames& names, const std::string& path);

/// Writes rows of numbers under a header (atomically).
void WriteTableCsv(const std::vector<std::string>& header, const Eigen::MatrixXd& rows,
                   const std::string& path);

}  // namespace neurodmc::metrics
