#include "controller/step_response_model.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace neurodmc::controller {

double StepResponseModel::TruncationResidual() const {
  if (horizon < 2) return 0.0;
  const double inputs = (input_step(horizon) - input_step(horizon - 1)).cwiseAbs().maxCoeff();
  const double disturbances =
      num_disturbances() > 0
          ? (disturbance_step(horizon) - disturbance_step(horizon - 1)).cwiseAbs().maxCoeff()
          : 0.0;
  return std::max(inputs, disturbances);
}

void StepResponseModel::Validate() const {
  if (!(sample_time > 0.0) || !std::isfinite(sample_time)) {
    throw std::invalid_argument("step-response model: sample time must be > 0, got " +
                                std::to_string(sample_time));
  }
  if (horizon < 1) {
    throw std::invalid_argument("step-response model: horizon must be ≥ 1, got " +
                                std::to_string(horizon));
  }
  if (input_steps.rows() % horizon != 0 || input_steps.rows() == 0 || input_steps.cols() == 0) {
    throw std::invalid_argument("step-response model: " + std::to_string(input_steps.rows()) +
                                " rows do not make a whole number of outputs over a horizon of " +
                                std::to_string(horizon));
  }
  if (disturbance_steps.rows() != input_steps.rows() && disturbance_steps.cols() > 0) {
    throw std::invalid_argument("step-response model: disturbance steps have " +
                                std::to_string(disturbance_steps.rows()) + " rows, MV steps " +
                                std::to_string(input_steps.rows()));
  }
  if (!input_steps.allFinite() || !disturbance_steps.allFinite()) {
    throw std::invalid_argument("step-response model: a coefficient is not finite");
  }
}

namespace {

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  std::string field;
  while (std::getline(in, field, ',')) {
    const auto first = field.find_first_not_of(" \t\r");
    const auto last = field.find_last_not_of(" \t\r");
    fields.push_back(first == std::string::npos ? "" : field.substr(first, last - first + 1));
  }
  return fields;
}

// A column of the header, "yI:uJ" or "yI:dJ" with 1-based I and J. (A hand parser: <regex>
// cost this file 6 s of compile time, 17 s under the sanitizers.)
struct ColumnName {
  int output = 0;
  char kind = 'u';
  int index = 0;
};
bool ParseColumnName(const std::string& name, ColumnName* column) {
  const char* at = name.data();
  const char* const end = at + name.size();
  const auto digits = [&](int* value) {
    if (at == end || *at < '0' || *at > '9') return false;
    const auto [next, error] = std::from_chars(at, end, *value);
    at = next;
    return error == std::errc();
  };
  const auto letter = [&](char expected) { return at != end && *at++ == expected; };
  if (!letter('y') || !digits(&column->output) || !letter(':')) return false;
  if (at == end || (*at != 'u' && *at != 'd')) return false;
  column->kind = *at++;
  return digits(&column->index) && at == end;
}

}  // namespace

StepResponseModel ReadStepResponseCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the step-response file");
  auto fail = [&](int line, const std::string& reason) {
    return std::runtime_error(path + ":" + std::to_string(line) + ": " + reason);
  };
  std::string text;
  if (!std::getline(in, text)) throw fail(1, "empty file; expected a header");
  const std::vector<std::string> header = SplitCsv(text);
  if (header.size() < 2 || header[0] != "time") {
    throw fail(1, "the header must start with 'time' and name at least one yI:uJ column");
  }
  // Each column is yI:uJ or yI:dJ; collect the sizes and where each column goes.
  struct Column {
    int output;
    bool disturbance;
    int index;
  };
  std::vector<Column> columns;
  int ny = 0, nu = 0, nd = 0;
  for (std::size_t c = 1; c < header.size(); ++c) {
    ColumnName name;
    if (!ParseColumnName(header[c], &name)) {
      throw fail(1, "column '" + header[c] + "' is not of the form yI:uJ or yI:dJ");
    }
    Column column{name.output - 1, name.kind == 'd', name.index - 1};
    if (column.output < 0 || column.index < 0) throw fail(1, "indices are 1-based");
    // Every element is named once, so no index exceeds the number of columns; a larger one
    // would also overflow ny · (nu + nd) below (found by tests/fuzz).
    const int elements = static_cast<int>(header.size()) - 1;
    if (column.output >= elements || column.index >= elements) {
      throw fail(1, "column '" + header[c] + "': an index above the " + std::to_string(elements) +
                        " elements the header names");
    }
    ny = std::max(ny, column.output + 1);
    (column.disturbance ? nd : nu) = std::max(column.disturbance ? nd : nu, column.index + 1);
    columns.push_back(column);
  }
  if (static_cast<long long>(columns.size()) != static_cast<long long>(ny) * (nu + nd)) {
    throw fail(1, "the header must name every one of the " + std::to_string(ny) + " × " +
                      std::to_string(nu + nd) + " elements once");
  }
  std::vector<std::vector<double>> rows;
  int line = 1;
  while (std::getline(in, text)) {
    ++line;
    if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string> fields = SplitCsv(text);
    if (fields.size() != header.size()) {
      throw fail(line, "expected " + std::to_string(header.size()) + " fields, got " +
                           std::to_string(fields.size()));
    }
    std::vector<double> values;
    for (const std::string& field : fields) {
      char* end = nullptr;
      const double value = std::strtod(field.c_str(), &end);
      if (end == field.c_str() || *end != '\0' || !std::isfinite(value)) {
        throw fail(line, "'" + field + "' is not a finite number");
      }
      values.push_back(value);
    }
    rows.push_back(std::move(values));
  }
  if (rows.empty()) throw fail(line, "no coefficient rows");
  const double sample_time = rows[0][0];
  if (!(sample_time > 0.0)) throw fail(2, "the first time must be the sample time, > 0");
  StepResponseModel model;
  model.sample_time = sample_time;
  model.horizon = static_cast<int>(rows.size());
  model.input_steps = Eigen::MatrixXd::Zero(model.horizon * ny, nu);
  model.disturbance_steps = Eigen::MatrixXd::Zero(model.horizon * ny, nd);
  for (int i = 0; i < model.horizon; ++i) {
    if (std::abs(rows[i][0] - (i + 1) * sample_time) > 1e-9 * sample_time * (i + 1)) {
      throw fail(i + 2, "times must be T, 2T, 3T, … with T = " + std::to_string(sample_time));
    }
    for (std::size_t c = 0; c < columns.size(); ++c) {
      const Column& column = columns[c];
      (column.disturbance ? model.disturbance_steps : model.input_steps)(
          i * ny + column.output, column.index) = rows[i][c + 1];
    }
  }
  try {
    model.Validate();
  } catch (const std::invalid_argument& e) {
    // What the reader's own checks let through (found by tests/fuzz: a header of
    // disturbance columns only), refused as the file's error it is.
    throw fail(1, e.what());
  }
  return model;
}

void WriteStepResponseCsv(const StepResponseModel& model, const std::string& path) {
  model.Validate();
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary);
    if (!out) throw std::runtime_error(path + ": cannot write the step-response file");
    out << "time";
    const int ny = model.num_outputs();
    for (int row = 0; row < ny; ++row) {
      for (int j = 0; j < model.num_inputs(); ++j) out << ",y" << row + 1 << ":u" << j + 1;
      for (int j = 0; j < model.num_disturbances(); ++j) out << ",y" << row + 1 << ":d" << j + 1;
    }
    out << '\n';
    char buffer[32];
    for (int i = 1; i <= model.horizon; ++i) {
      std::snprintf(buffer, sizeof buffer, "%.17g", i * model.sample_time);
      out << buffer;
      for (int row = 0; row < ny; ++row) {
        for (int j = 0; j < model.num_inputs(); ++j) {
          std::snprintf(buffer, sizeof buffer, ",%.17g", model.input_step(i)(row, j));
          out << buffer;
        }
        for (int j = 0; j < model.num_disturbances(); ++j) {
          std::snprintf(buffer, sizeof buffer, ",%.17g", model.disturbance_step(i)(row, j));
          out << buffer;
        }
      }
      out << '\n';
    }
    if (!out.flush()) throw std::runtime_error(path + ": write failed");
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    throw std::runtime_error(path + ": cannot replace the file");
  }
}

}  // namespace neurodmc::controller
