#pragma once

#include <string>

namespace neurodmc::metrics {

/// Writes text to a file atomically: a temporary file beside it, then a rename, so a reader
/// (or a crash) never sees half a file. @throws std::runtime_error when it cannot be written.
void WriteTextFile(const std::string& path, const std::string& text);

}  // namespace neurodmc::metrics
