#include "mixing_tank.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mixing_tank {

namespace {
// A nearly empty tank would divide the energy balance by zero; it never gets there at the
// operating point, and the clamp keeps a bad control from producing NaNs.
constexpr double kMinLevelM = 1e-3;
}  // namespace

MixingTank::MixingTank(const TankParameters& parameters, const OperatingPoint& start,
                       double sample_time_min)
    : parameters_(parameters),
      sample_time_(sample_time_min),
      state_(start.state),
      applied_flows_{start.hot_flow, start.cold_flow} {
  const double delay_samples = parameters.sensor_delay_min / sample_time_min;
  if (sample_time_min <= 0.0 || std::abs(delay_samples - std::round(delay_samples)) > 1e-9) {
    throw std::invalid_argument("the sensor delay must be a whole number of sample times");
  }
  pipe_.assign(static_cast<std::size_t>(std::lround(delay_samples)), start.state.temperature_c);
}

TankState MixingTank::Derivative(const TankState& x, double hot_flow, double cold_flow,
                                 double cold_supply_c) const {
  const double level = std::max(x.level_m, kMinLevelM);
  const double outflow = parameters_.valve_l_per_min * std::sqrt(level);
  const double volume = parameters_.area_l_per_m * level;
  TankState dx;
  dx.level_m = (hot_flow + cold_flow - outflow) / parameters_.area_l_per_m;
  dx.temperature_c = (hot_flow * (parameters_.hot_supply_c - x.temperature_c) +
                      cold_flow * (cold_supply_c - x.temperature_c)) /
                     volume;
  return dx;
}

bool MixingTank::Advance(double hot_flow, double cold_flow, double cold_supply_c) {
  const double hot = std::clamp(hot_flow, 0.0, parameters_.max_flow_l_per_min);
  const double cold = std::clamp(cold_flow, 0.0, parameters_.max_flow_l_per_min);
  const bool clamped = hot != hot_flow || cold != cold_flow;
  applied_flows_ = {hot, cold};
  // The outlet temperature at the start of the period enters the sensor's pipe.
  pipe_.push_back(state_.temperature_c);
  const int steps =
      std::max(1, static_cast<int>(std::ceil(sample_time_ / parameters_.integration_step_min)));
  const double h = sample_time_ / steps;
  auto plus = [](const TankState& x, const TankState& dx, double factor) {
    return TankState{x.level_m + factor * dx.level_m, x.temperature_c + factor * dx.temperature_c};
  };
  for (int i = 0; i < steps; ++i) {  // classic fourth-order Runge-Kutta
    const TankState k1 = Derivative(state_, hot, cold, cold_supply_c);
    const TankState k2 = Derivative(plus(state_, k1, h / 2), hot, cold, cold_supply_c);
    const TankState k3 = Derivative(plus(state_, k2, h / 2), hot, cold, cold_supply_c);
    const TankState k4 = Derivative(plus(state_, k3, h), hot, cold, cold_supply_c);
    state_.level_m += h / 6 * (k1.level_m + 2 * k2.level_m + 2 * k3.level_m + k4.level_m);
    state_.temperature_c +=
        h / 6 * (k1.temperature_c + 2 * k2.temperature_c + 2 * k3.temperature_c + k4.temperature_c);
  }
  state_.level_m = std::max(state_.level_m, kMinLevelM);
  if (!pipe_.empty()) pipe_.pop_front();
  return clamped;
}

std::array<double, 2> MixingTank::Measured() const {
  return {state_.level_m, pipe_.empty() ? state_.temperature_c : pipe_.front()};
}

}  // namespace mixing_tank
