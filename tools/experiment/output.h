#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "tools/experiment/closed_loop.h"

namespace neurodmc::experiment {

/// One curve of a panel: column `y_column` against column `x_column` of a CSV file.
struct Series {
  std::string csv;
  int x_column = 1;  ///< 1-based, as gnuplot counts
  int y_column = 2;
  std::string label;
};

struct Panel {
  std::string ylabel;
  bool log_y = false;
  std::vector<Series> series;
};

/// A PNG of one or more panels stacked vertically, sharing the x axis.
struct Figure {
  std::string png;
  std::string title;
  std::string xlabel;
  std::vector<Panel> panels;
};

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

/// Renders the figure with gnuplot (pngcairo). Returns false, with a warning on stderr,
/// when gnuplot is missing or fails; the CSV data stay either way.
bool RenderFigure(const Figure& figure, const std::string& folder);

/// Writes text to a file atomically.
void WriteTextFile(const std::string& path, const std::string& text);

}  // namespace neurodmc::experiment
