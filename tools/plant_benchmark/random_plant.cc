#include "tools/plant_benchmark/random_plant.h"

#include <Eigen/QR>
#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "common/random.h"

namespace neurodmc::plant_benchmark {

namespace {

constexpr double kPi = 3.14159265358979323846;

// A standard normal draw (Box-Muller on common/random.h's uniform, whose bits the standard
// fixes; std::normal_distribution's are not).
double Gaussian(Rng& rng) {
  const double u1 = 1.0 - UniformReal(rng, 0.0, 1.0);  // (0, 1]: log is finite
  const double u2 = UniformReal(rng, 0.0, 1.0);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
}

// A Haar-random orthogonal matrix: Q of the QR of a Gaussian matrix, its columns' signs
// taken from R's diagonal (without that, Q is not uniformly distributed).
Eigen::MatrixXd RandomOrthogonal(Rng& rng, int n) {
  Eigen::MatrixXd gaussian(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) gaussian(i, j) = Gaussian(rng);
  }
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(gaussian);
  Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd r = qr.matrixQR().triangularView<Eigen::Upper>();
  for (int j = 0; j < n; ++j) {
    if (r(j, j) < 0.0) q.col(j) = -q.col(j);
  }
  return q;
}

int UniformInt(Rng& rng, int lo, int hi) {
  return lo + static_cast<int>(UniformIndex(rng, static_cast<std::uint64_t>(hi - lo + 1)));
}

double LogUniform(Rng& rng, double lo, double hi) {
  return std::exp(UniformReal(rng, std::log(lo), std::log(hi)));
}

void Check(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("RandomPlantRanges: " + what);
}

// The shortest of 15 to 17 significant digits that reads back as the same double.
std::string ExactNumber(double value) {
  char text[32];
  for (int digits = 15; digits <= 17; ++digits) {
    std::snprintf(text, sizeof text, "%.*g", digits, value);
    if (std::strtod(text, nullptr) == value) break;
  }
  return text;
}

void WriteSignals(std::ostringstream& out, const std::string& key, const std::string& prefix,
                  const Eigen::VectorXd& steady_state) {
  out << key << ":\n";
  for (Eigen::Index i = 0; i < steady_state.size(); ++i) {
    out << "  - {name: " << prefix << i + 1 << ", steady_state: " << ExactNumber(steady_state(i))
        << "}\n";
  }
}

}  // namespace

std::uint64_t PlantSeed(std::uint64_t base_seed, int index) {
  // SplitMix64 (Steele, Lea & Flood 2014) of the base, then of the index.
  auto mix = [](std::uint64_t z) {
    z += 0x9E3779B97F4A7C15ULL;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  };
  return mix(mix(base_seed) ^ static_cast<std::uint64_t>(index));
}

RandomPlant MakeRandomPlant(std::uint64_t seed, const RandomPlantRanges& r) {
  Check(1 <= r.min_size && r.min_size <= r.max_size, "need 1 ≤ min_size ≤ max_size");
  Check(1 <= r.min_disturbances && r.min_disturbances <= r.max_disturbances,
        "need 1 ≤ min_disturbances ≤ max_disturbances");
  Check(r.max_condition >= 1.0, "max_condition must be ≥ 1");
  Check(0.0 < r.min_largest_gain && r.min_largest_gain <= r.max_largest_gain,
        "need 0 < min_largest_gain ≤ max_largest_gain");
  Check(0.0 < r.min_time_constant && r.min_time_constant <= r.max_time_constant,
        "need 0 < min_time_constant ≤ max_time_constant");
  Check(r.max_input_dead_time >= 0.0 && r.max_extra_disturbance_dead_time >= 0.0,
        "dead times must be ≥ 0");
  Check(0.0 < r.min_disturbance_gain_fraction && r.min_disturbance_gain_fraction <= 1.0,
        "min_disturbance_gain_fraction must be in (0, 1]");

  // The draws come in this fixed order; changing it changes every benchmark.
  Rng rng(seed);
  RandomPlant p;
  p.seed = seed;
  char name[40];
  std::snprintf(name, sizeof name, "random-%016" PRIx64, seed);
  p.name = name;
  const int n = UniformInt(rng, r.min_size, r.max_size);
  const int nd = UniformInt(rng, r.min_disturbances, r.max_disturbances);
  p.size = n;
  p.num_disturbances = nd;
  p.condition = LogUniform(rng, 1.0, r.max_condition);

  // G(0) = U diag(σ) Vᵀ, σ log-spaced from 1 down to 1 / cond; then scaled so that its
  // largest element is the drawn largest gain (a scale keeps the condition number).
  const Eigen::MatrixXd u = RandomOrthogonal(rng, n);
  const Eigen::MatrixXd v = RandomOrthogonal(rng, n);
  Eigen::VectorXd sigma(n);
  for (int i = 0; i < n; ++i) {
    sigma(i) = n == 1 ? 1.0 : std::pow(p.condition, -static_cast<double>(i) / (n - 1));
  }
  const Eigen::MatrixXd unscaled = u * sigma.asDiagonal() * v.transpose();
  const double largest_gain = LogUniform(rng, r.min_largest_gain, r.max_largest_gain);
  p.steady_gain = unscaled * (largest_gain / unscaled.cwiseAbs().maxCoeff());

  p.disturbance_steady_gain.resize(n, nd);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < nd; ++k) {
      const double magnitude = UniformReal(rng, r.min_disturbance_gain_fraction, 1.0);
      const double sign = UniformIndex(rng, 2) == 0 ? -1.0 : 1.0;
      p.disturbance_steady_gain(i, k) = sign * magnitude * largest_gain;
    }
  }

  // Dynamics: every element first order (τ > 0: stable) with a dead time.
  const int columns = n + nd;
  std::vector<plant::FirstOrderDeadTime> elements(static_cast<std::size_t>(n * columns));
  auto at = [&](int i, int j) -> plant::FirstOrderDeadTime& {
    return elements[static_cast<std::size_t>(i * columns + j)];
  };
  for (int i = 0; i < n; ++i) {
    double fastest_mv = r.max_input_dead_time;
    for (int j = 0; j < n; ++j) {
      at(i, j).gain = p.steady_gain(i, j);
      at(i, j).time_constant = UniformReal(rng, r.min_time_constant, r.max_time_constant);
      at(i, j).dead_time = UniformReal(rng, 0.0, r.max_input_dead_time);
      fastest_mv = std::min(fastest_mv, at(i, j).dead_time);
    }
    for (int k = 0; k < nd; ++k) {
      plant::FirstOrderDeadTime& e = at(i, n + k);
      e.gain = p.disturbance_steady_gain(i, k);
      e.time_constant = UniformReal(rng, r.min_time_constant, r.max_time_constant);
      e.dead_time = UniformReal(rng, 0.0, fastest_mv + r.max_extra_disturbance_dead_time);
    }
  }
  p.transfer_functions = plant::TransferFunctionMatrix(n, n, nd, std::move(elements));

  // Operating values, so that the files exercise absolute units; the loops run in deviations.
  auto levels = [&](int count, double lo, double hi) {
    Eigen::VectorXd values(count);
    for (int i = 0; i < count; ++i) values(i) = std::round(UniformReal(rng, lo, hi) * 10.0) / 10.0;
    return values;
  };
  p.output_steady_state = levels(n, 0.0, 100.0);
  p.input_steady_state = levels(n, 0.0, 10.0);
  p.disturbance_steady_state = levels(nd, 0.0, 10.0);
  return p;
}

std::string PlantFileYaml(const RandomPlant& p) {
  std::ostringstream out;
  out << "# A random FOPDT plant of neurodmc-plant-benchmark (tools/plant_benchmark), seed "
      << p.seed << ".\n# " << p.size << " x " << p.size << ", " << p.num_disturbances
      << " measured disturbance(s), cond(G(0)) = " << ExactNumber(p.condition)
      << ". Deviation variables; times in minutes.\n"
      << "name: " << p.name << "\ntype: transfer_function_matrix\ntime_unit: min\n"
      << "sample_time: " << ExactNumber(p.sample_time) << "\n";
  WriteSignals(out, "outputs", "y", p.output_steady_state);
  WriteSignals(out, "inputs", "u", p.input_steady_state);
  WriteSignals(out, "disturbances", "d", p.disturbance_steady_state);
  out << "# One row per output; in each, one [gain, time_constant, dead_time] per input, then "
         "one\n# per disturbance.\ntransfer_functions:\n";
  const plant::TransferFunctionMatrix& g = p.transfer_functions;
  for (int i = 0; i < g.num_outputs(); ++i) {
    out << "  - [";
    for (int j = 0; j < g.num_columns(); ++j) {
      const plant::FirstOrderDeadTime& e = g.at(i, j);
      out << (j ? ", " : "") << "[" << ExactNumber(e.gain) << ", " << ExactNumber(e.time_constant)
          << ", " << ExactNumber(e.dead_time) << "]";
    }
    out << "]\n";
  }
  return out.str();
}

double SlowestSettling(const RandomPlant& p, double factor) {
  const plant::TransferFunctionMatrix& g = p.transfer_functions;
  double slowest = 0.0;
  for (int i = 0; i < g.num_outputs(); ++i) {
    for (int j = 0; j < g.num_columns(); ++j) {
      const plant::FirstOrderDeadTime& e = g.at(i, j);
      slowest = std::max(slowest, (e.dead_time + factor * e.time_constant) / p.sample_time);
    }
  }
  return slowest;
}

}  // namespace neurodmc::plant_benchmark
