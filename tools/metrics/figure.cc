#include "tools/metrics/figure.h"

#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "tools/metrics/atomic_file.h"

namespace neurodmc::metrics {

namespace {

std::string Quote(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) quoted += c == '\'' ? std::string("''") : std::string(1, c);
  return quoted + "'";
}

}  // namespace

bool RenderFigure(const Figure& figure, const std::string& folder) {
  const int panels = static_cast<int>(figure.panels.size());
  std::ostringstream script;
  script << "set terminal pngcairo size 1000," << 260 * panels + 80 << " font 'sans,10'\n"
         << "set output " << Quote(figure.png) << "\n"
         << "set datafile separator ','\n"
         << "set key outside right top\n"
         // Fixed margins: every panel's plot area is the same width whatever its tick labels
         // and key, so the stacked panels share one time axis to the eye as well.
         << "set lmargin 12\n"
         << "set rmargin at screen 0.76\n"
         << "set grid\n"
         << "set multiplot layout " << panels << ",1 title " << Quote(figure.title) << "\n";
  for (int p = 0; p < panels; ++p) {
    const Panel& panel = figure.panels[static_cast<std::size_t>(p)];
    // On a log axis, 0.001 rather than gnuplot's fixed-width 0.0010000.
    script << (panel.log_y ? "set logscale y\nset format y '%g'\n"
                           : "unset logscale y\nset format y '% h'\n");
    if (panel.y_min != 0.0 || panel.y_max != 0.0) {
      script << "set yrange [" << panel.y_min << ":" << panel.y_max << "]\n";
    } else {
      script << "set autoscale y\n";
    }
    script << "set ylabel " << Quote(panel.ylabel) << "\n"
           << "set xlabel " << Quote(p + 1 == panels ? figure.xlabel : "") << "\n"
           << "plot ";
    for (std::size_t s = 0; s < panel.series.size(); ++s) {
      const Series& series = panel.series[s];
      // An empty field (a sample without that value: a bad reading, a lost message) breaks
      // the line, rather than a straight line drawn across the gap as if it were data.
      script << (s ? ", " : "") << Quote(series.csv) << " skip 1 using " << series.x_column
             << ":(valid(" << series.y_column << ") ? column(" << series.y_column
             << ") : NaN) with lines lw 1.5 title " << Quote(series.label);
    }
    script << "\n";
  }
  script << "unset multiplot\n";
  const std::string script_path = folder + "/" + figure.png + ".gp";
  WriteTextFile(script_path, script.str());
  const std::string command =
      "cd " + Quote(folder) + " && gnuplot " + Quote(figure.png + ".gp") + " 2>/dev/null";
  if (std::system(command.c_str()) != 0) {
    std::fprintf(stderr, "warning: gnuplot could not draw %s (is gnuplot-nox installed?)\n",
                 figure.png.c_str());
    return false;
  }
  return true;
}

}  // namespace neurodmc::metrics
