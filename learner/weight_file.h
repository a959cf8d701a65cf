#pragma once

#include <string>
#include <vector>

#include "learner/mlp.h"

namespace neurodmc::learner {

/// The version written in the first line of a weight file that holds the network alone.
inline constexpr int kWeightFileVersion = 1;
/// The version of a weight file that also carries lines of another layer after the
/// network (a controller checkpoint: controller/app/controller_checkpoint.h).
inline constexpr int kWeightFileVersionWithTrailer = 2;

/// The lines a version-2 weight file carries after the network, which the layer that wrote
/// them reads: the learner only keeps them.
struct WeightFileTrailer {
  int version = kWeightFileVersion;  ///< the file's version (1: no trailer)
  int first_line = 0;                ///< the 1-based line number of lines[0] in the file
  std::vector<std::string> lines;    ///< without their line ends
};

/// How far a write goes before the rename that makes it the file.
enum class Durability {
  kSynced,      ///< fsynced, then renamed (and the folder synced): survives a power loss
  kAtomicOnly,  ///< renamed without fsync: whole or absent after a crash of the process
                ///< (kill -9 loses nothing the kernel holds), an older file after a power loss
};

/// Writes the network (layer sizes, bias flag, every weight with 17 significant
/// digits, so that a reload is bit-identical). The write is atomic: a temporary file
/// in the same folder, flushed, then renamed over `path`. A non-empty @p trailer (lines,
/// each ending in '\n', none of them "end") makes it version 2, with those lines after the
/// network.
/// @throws std::runtime_error when the file cannot be written.
void SaveWeights(const Mlp& network, const std::string& path, const std::string& trailer = {},
                 Durability durability = Durability::kSynced);

/// Reads a weight file written by SaveWeights, of either version; a version 2 file's
/// trailer goes to @p trailer (when given) unread.
/// @throws std::runtime_error naming the file and the reason (missing, wrong version,
/// malformed, non-finite weight).
Mlp LoadWeights(const std::string& path, WeightFileTrailer* trailer = nullptr);

}  // namespace neurodmc::learner
