#pragma once

namespace neurodmc {

/// The default pace of every process that runs a simulated plant in real time (the plant,
/// the launcher, and a clocked controller): simulated seconds per wall-clock second. At
/// 36000 a Wood-Berry sample of 3 min takes 5 ms, a cycle of 300 samples 1.5 s. A real plant
/// runs at 1 (a clocked controller of one: --time-scale 1, or --period).
inline constexpr double kDefaultTimeScale = 36000.0;

}  // namespace neurodmc
