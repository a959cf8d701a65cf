#pragma once

#include <string>
#include <vector>

namespace neurodmc::metrics {

/// An axis label: "name [unit]", or the name alone when the unit is not known.
std::string WithUnit(const std::string& name, const std::string& unit);

/// The unit of signal @p i, or none when @p units does not hold it (a log or a trace that
/// recorded no units).
std::string UnitOf(const std::vector<std::string>& units, int i);

/// The unit of an ISE, T · Σ_k e(k)²: the CV's unit squared times the time unit (gnuplot's
/// enhanced text draws ^2 as a superscript); none without the CV's unit.
std::string IseUnit(const std::string& cv_unit, const std::string& time_unit);

}  // namespace neurodmc::metrics
