#pragma once

// The plant's loop: waits for a controller, publishes the set point, then one measurement
// and one disturbance per sample at its own rate (sample 0 is a handshake, offered again
// every second until a control answers it), holds the controls as they come, prints the
// ISE of each cycle, and writes the summary at the end.

#include <atomic>

#include "tank_options.h"

namespace mixing_tank {

// The process's exit codes.
enum ExitCode : int { kExitOk = 0, kExitFailure = 1, kExitBadInput = 2, kExitTimeout = 3 };

// Runs until the last cycle or until `stop` is set; returns an ExitCode.
int RunTank(const TankOptions& options, const std::atomic<bool>& stop);

}  // namespace mixing_tank
