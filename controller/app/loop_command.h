#pragma once

#include <cstdint>
#include <string>

namespace neurodmc::controller {

/// An operator's command to one loop, as the transport hands it over (the wire's
/// OperatorCommand, converted by the adapter).
struct LoopCommand {
  enum class Kind { kLearningOn, kLearningOff, kResetWeights, kSaveWeights, kAuto, kManual };

  std::uint64_t id = 0;  ///< chosen by the sender; a repeat of the last id is ignored
  Kind kind = Kind::kAuto;
  std::string argument;  ///< kSaveWeights: the file (empty: the loop's checkpoint file)
};

}  // namespace neurodmc::controller
