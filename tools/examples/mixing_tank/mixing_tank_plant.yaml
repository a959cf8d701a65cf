# The mixing tank of this example (mixing_tank.h), as the controller sees it: its sizes,
# units and operating point, and its transfer functions, linearised at that point (README.md
# derives them). Times in minutes; the plant publishes every 0.5 min.
name: mixing-tank
type: transfer_function_matrix
time_unit: min
sample_time: 0.5
outputs:
  - {name: level, unit: m, steady_state: 1.0}
  - {name: temperature, unit: degC, steady_state: 50.0}   # measured 1 min downstream
inputs:
  - {name: hot_flow, unit: L/min, steady_state: 50.0}     # 80 °C supply
  - {name: cold_flow, unit: L/min, steady_state: 50.0}
disturbances:
  - {name: cold_supply_temperature, unit: degC, steady_state: 20.0}
# One row per output; in each, [gain, time_constant, dead_time] per input, then per
# disturbance. Level: K = 2 h/F = 0.02 m per L/min, τ = 2 A h/F = 10 min; the cold-supply
# temperature does not move it (gain 0). Temperature: τ = A h/F = 5 min, K = (T_h − T)/F =
# 0.3, (T_c − T)/F = −0.3 °C per L/min and F_c/F = 0.5 °C/°C, all behind the sensor's 1 min.
transfer_functions:
  - [[0.02, 10.0, 0.0], [0.02, 10.0, 0.0], [0.0, 5.0, 0.0]]
  - [[0.3, 5.0, 1.0], [-0.3, 5.0, 1.0], [0.5, 5.0, 1.0]]
