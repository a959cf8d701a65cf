#pragma once

#include <optional>
#include <string>

#include "controller/controller_node.h"
#include "learner/mlp.h"
#include "learner/weight_file.h"

namespace neurodmc::controller {

/// The version of the node memory that a checkpoint carries after its weights (the first
/// line of the weight file's trailer, learner/weight_file.h).
inline constexpr int kNodeMemoryVersion = 1;

/// What a checkpoint file holds: the network, and (version 2) the loop's id and the memory
/// of its ControllerNode, from which a restarted controller goes on where this one was.
struct Checkpoint {
  learner::Mlp network;
  std::string loop_id;               ///< empty for a version-1 weight file
  std::optional<NodeMemory> memory;  ///< none in a version-1 weight file (the weights alone)
};

/// Writes a checkpoint of loop @p loop_id: a version-2 weight file, the network and then
/// @p memory, every number with 17 significant digits (a reload is bit-identical), atomically
/// (a temporary file in the same folder, flushed, renamed over @p path; learner::SaveWeights).
/// Not real-time safe: it formats, allocates and writes a file.
/// @throws std::runtime_error naming the file and the reason (it cannot be written, a
/// non-finite value).
void SaveCheckpoint(const std::string& path, const learner::Mlp& network, const NodeMemory& memory,
                    const std::string& loop_id,
                    learner::Durability durability = learner::Durability::kSynced);

/// Reads a checkpoint written by SaveCheckpoint, or an old weight file (version 1: the
/// network alone, no memory).
/// @throws std::runtime_error naming the file and the reason (missing, an unsupported
/// version, malformed or cut short with its line, a non-finite value).
Checkpoint LoadCheckpoint(const std::string& path);

/// Why @p memory does not fit @p node (a vector of other sizes: another plant, model,
/// horizon or network), naming the first such field and both sizes; empty when it fits.
/// ControllerNode::Restore refuses what this names.
std::string MemoryMisfit(const NodeMemory& memory, const ControllerNode& node);

}  // namespace neurodmc::controller
