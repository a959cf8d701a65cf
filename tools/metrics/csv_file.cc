#include "tools/metrics/csv_file.h"

#include <cstdio>
#include <sstream>

#include "tools/metrics/atomic_file.h"

namespace neurodmc::metrics {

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

}  // namespace neurodmc::metrics
