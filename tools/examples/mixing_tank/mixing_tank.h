#pragma once

// A heated blending tank: hot and cold water flow in, the mix drains through a valve at
// the bottom. The plant of this example; it knows nothing of DDS or of neurodmc.
//
//   A dh/dt  = F_h + F_c − c_v √h                         (volume balance)
//   A h dT/dt = F_h (T_h − T) + F_c (T_c − T)              (energy balance, constant ρ c_p)
//
// CVs: level h [m] and outlet temperature T [°C], the temperature measured in the outlet
// pipe 1 min downstream (a pure transport delay). MVs: hot flow F_h and cold flow F_c
// [L/min]. Measured disturbance: the cold-supply temperature T_c [°C]. Time in minutes.

#include <array>
#include <cstddef>
#include <deque>

namespace mixing_tank {

struct TankParameters {
  double area_l_per_m = 500.0;         // A: litres per metre of level (0.5 m²)
  double valve_l_per_min = 100.0;      // c_v: outflow at 1 m of level [L/min/√m]
  double hot_supply_c = 80.0;          // T_h
  double sensor_delay_min = 1.0;       // outlet pipe to the temperature sensor
  double max_flow_l_per_min = 150.0;   // a valve fully open; a flow is never below 0
  double integration_step_min = 0.05;  // RK4 step (the fastest time constant is 5 min)
};

struct TankState {
  double level_m = 1.0;
  double temperature_c = 50.0;
};

// The operating point: every variable at its steady state. F_h = F_c = 50 L/min of
// 80 °C and 20 °C water hold 1 m at 50 °C.
struct OperatingPoint {
  TankState state;
  double hot_flow = 50.0;
  double cold_flow = 50.0;
  double cold_supply_c = 20.0;
};

class MixingTank {
 public:
  // Starts at the operating point, with the sensor's pipe full of water at its temperature.
  // Throws std::invalid_argument when the delay is not a whole number of samples.
  MixingTank(const TankParameters& parameters, const OperatingPoint& start, double sample_time_min);

  // Integrates one sample period with the flows and the supply temperature held (zero-order
  // hold). Flows outside [0, max] are clamped, as a real valve would; returns whether any was.
  bool Advance(double hot_flow, double cold_flow, double cold_supply_c);

  // The CVs as the sensors read them now: {level, delayed temperature}.
  std::array<double, 2> Measured() const;
  // The flows the valves let through over the last period {hot, cold}: the readback the
  // controller gets with the next measurement (the operating point's before any Advance).
  const std::array<double, 2>& applied_flows() const { return applied_flows_; }
  const TankState& state() const { return state_; }
  double sample_time() const { return sample_time_; }

 private:
  TankState Derivative(const TankState& x, double hot_flow, double cold_flow,
                       double cold_supply_c) const;

  TankParameters parameters_;
  double sample_time_;
  TankState state_;
  std::deque<double> pipe_;  // outlet temperatures on their way to the sensor, oldest first
  std::array<double, 2> applied_flows_;
};

}  // namespace mixing_tank
