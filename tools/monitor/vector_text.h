#pragma once

#include <string>
#include <vector>

namespace neurodmc::monitor {

/// Formats a double as the shortest text that reads back to the same bits (std::to_chars),
/// e.g. "0.1", "-0", "1e-300". NaN and infinities give "nan", "inf", "-inf".
std::string FormatExact(double value);

/// A vector of doubles as a JSON array whose numbers read back bit for bit:
/// "[0.1,-0,3]". JSON has no NaN or infinity, so NaN is written as null and ±∞ as ±1e999
/// (valid JSON that every double parser, SQLite's json_extract included, reads as ±∞).
std::string EncodeVector(const std::vector<double>& values);

/// The inverse of EncodeVector (null → NaN, ±1e999 → ±∞).
/// @throws std::invalid_argument naming the text when it is not such an array.
std::vector<double> DecodeVector(const std::string& text);

}  // namespace neurodmc::monitor
