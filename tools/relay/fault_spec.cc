#include "tools/relay/fault_spec.h"

#include <sstream>

#include "common/config_error.h"

namespace neurodmc::relay {

namespace {

void CheckShare(double share, const char* option) {
  if (!(share >= 0.0 && share <= 1.0)) {
    std::ostringstream reason;
    reason << "a share must be within 0 and 1, got " << share;
    throw config::ConfigError("the command line", option, reason.str());
  }
}

}  // namespace

void Validate(const FaultSpec& spec) {
  CheckShare(spec.loss, "--loss");
  CheckShare(spec.duplicate, "--duplicate");
  CheckShare(spec.reorder, "--reorder");
  CheckShare(spec.delay, "--delay-probability");
  const double total = spec.loss + spec.duplicate + spec.reorder + spec.delay;
  if (total > 1.0 + 1e-12) {
    std::ostringstream reason;
    reason << "--loss, --duplicate, --reorder and --delay-probability add up to " << total
           << ": each sample meets one fault at most, so they must not exceed 1";
    throw config::ConfigError("the command line", "--loss", reason.str());
  }
  if (spec.delay_samples < 1) {
    throw config::ConfigError("the command line", "--delay-samples",
                              "must be at least 1, got " + std::to_string(spec.delay_samples));
  }
}

std::string Describe(const FaultSpec& spec) {
  if (!spec.any()) return "none";
  std::ostringstream text;
  text << "loss " << 100 * spec.loss << " %, duplicate " << 100 * spec.duplicate << " %, reorder "
       << 100 * spec.reorder << " %, delay by " << spec.delay_samples << " samples "
       << 100 * spec.delay << " % (seed " << spec.seed << ")";
  return text.str();
}

}  // namespace neurodmc::relay
