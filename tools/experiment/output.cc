#include "tools/experiment/output.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace neurodmc::experiment {

void WriteTextFile(const std::string& path, const std::string& text) {
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary);
    out << text;
    if (!out.flush()) throw std::runtime_error(path + ": cannot write");
  }
  std::filesystem::rename(temporary, path);
}

namespace {

void AppendRow(std::ostringstream& out, const double* values, int count) {
  char buffer[32];
  for (int i = 0; i < count; ++i) {
    std::snprintf(buffer, sizeof buffer, i == 0 ? "%.10g" : ",%.10g", values[i]);
    out << buffer;
  }
  out << '\n';
}

}  // namespace

void WriteTableCsv(const std::vector<std::string>& header, const Eigen::MatrixXd& rows,
                   const std::string& path) {
  std::ostringstream out;
  for (std::size_t i = 0; i < header.size(); ++i) out << (i ? "," : "") << header[i];
  out << '\n';
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> row_major = rows;
  for (Eigen::Index k = 0; k < row_major.rows(); ++k) {
    AppendRow(out, row_major.row(k).data(), static_cast<int>(row_major.cols()));
  }
  WriteTextFile(path, out.str());
}

void WriteTraceCsv(const Trace& trace, const SignalNames& names, const std::string& path) {
  std::vector<std::string> header{"time"};
  auto add = [&](const std::string& prefix, const std::vector<std::string>& signals) {
    for (const std::string& s : signals) header.push_back(prefix + ":" + s);
  };
  add("y", names.outputs);
  add("r", names.outputs);
  add("d", names.disturbances);
  add("u", names.inputs);
  add("u_dmc", names.inputs);
  add("u_network", names.inputs);
  add("delta_u_model", names.inputs);
  add("delta_u_disturbance", names.inputs);
  Eigen::MatrixXd rows(trace.time.size(), static_cast<Eigen::Index>(header.size()));
  rows << trace.time, trace.y, trace.r, trace.d, trace.u, trace.u_dmc, trace.u_network,
      trace.delta_u_model, trace.delta_u_disturbance;
  WriteTableCsv(header, rows, path);
}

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
         << "set grid\n"
         << "set multiplot layout " << panels << ",1 title " << Quote(figure.title) << "\n";
  for (int p = 0; p < panels; ++p) {
    const Panel& panel = figure.panels[static_cast<std::size_t>(p)];
    script << (panel.log_y ? "set logscale y\n" : "unset logscale y\n")
           << "set ylabel " << Quote(panel.ylabel) << "\n"
           << "set xlabel " << Quote(p + 1 == panels ? figure.xlabel : "") << "\n"
           << "plot ";
    for (std::size_t s = 0; s < panel.series.size(); ++s) {
      const Series& series = panel.series[s];
      script << (s ? ", " : "") << Quote(series.csv) << " skip 1 using " << series.x_column << ":"
             << series.y_column << " with lines lw 1.5 title " << Quote(series.label);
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

}  // namespace neurodmc::experiment
