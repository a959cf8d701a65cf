#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace neurodmc::plant {

/// A fault on purpose on a simulated plant's published CVs (neurodmc-plant --bad-reading): a
/// CV reads NaN, as a broken transmitter's would, over a range of samples. The plant's own
/// outputs (and its ISE) are untouched: only what the controller reads goes bad.
class SensorFaults {
 public:
  SensorFaults() = default;
  /// Each of @p specs is `CV:FROM:TO`: the CV by name (of @p output_names) or 1-based index,
  /// and the samples [FROM, TO) that read NaN.
  /// @throws config::ConfigError (naming --bad-reading) on a spec that does not parse, an
  /// unknown CV or FROM ≥ TO.
  SensorFaults(const std::vector<std::string>& specs, const std::vector<std::string>& output_names);

  /// Makes the CVs that are bad at sample @p k read NaN. Real-time safe.
  void Apply(long k, Eigen::VectorXd* measurement) const;
  bool empty() const { return faults_.empty(); }

 private:
  struct Fault {
    int cv = 0;
    long from = 0, to = 0;
  };
  std::vector<Fault> faults_;
};

}  // namespace neurodmc::plant
