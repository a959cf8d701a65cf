#pragma once

#include <cstdint>

namespace neurodmc::dds {

/// The bits of ControllerStatus.learning_warnings (idl/controller_status.idl), for readers
/// of the status. The controller's learning watch (learner/learning_watch.h) raises them.
inline constexpr std::uint32_t kOutputAtBoundWarning = 1u << 0;
inline constexpr std::uint32_t kLearningWorsensWarning = 1u << 1;

/// A warning's bit, its stable name (summary.json, logs) and a label for a live view.
struct LearningWarningName {
  std::uint32_t bit;
  const char* name;
  const char* label;
};

/// Every warning this build knows, in bit order.
inline constexpr LearningWarningName kLearningWarningNames[] = {
    {kOutputAtBoundWarning, "output_at_bound", "output at bound"},
    {kLearningWorsensWarning, "learning_worsens", "learning worsens"},
};

}  // namespace neurodmc::dds
