#pragma once

#include <string>
#include <vector>

namespace neurodmc::metrics {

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
  /// The y axis' range; both 0: gnuplot's own.
  double y_min = 0.0;
  double y_max = 0.0;
};

/// A PNG of one or more panels stacked vertically, sharing the x axis.
struct Figure {
  std::string png;
  std::string title;
  std::string xlabel;
  std::vector<Panel> panels;
};

/// Renders the figure with gnuplot (pngcairo). Returns false, with a warning on stderr,
/// when gnuplot is missing or fails; the CSV data stay either way.
bool RenderFigure(const Figure& figure, const std::string& folder);

}  // namespace neurodmc::metrics
