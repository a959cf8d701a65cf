# The Wood & Berry (1973) methanol-water column as printed in Lee & Park (1992), Eq. 14.
# Deviation variables; times in minutes. The paper samples every 3 min.
name: wood-berry-paper
type: transfer_function_matrix
time_unit: min
sample_time: 3.0
outputs:
  - {name: x_D, unit: mol%, steady_state: 96.25}   # overhead methanol
  - {name: x_B, unit: mol%, steady_state: 0.5}     # bottom methanol
inputs:
  - {name: reflux, unit: lb/min, steady_state: 1.95}
  - {name: steam, unit: lb/min, steady_state: 1.71}
disturbances:
  - {name: feed, unit: lb/min, steady_state: 2.45}
# One row per output; in each, one [gain, time_constant, dead_time] per input, then one
# per disturbance.
transfer_functions:
  - [[12.8, 16.7, 1.0], [-18.9, 21.0, 3.0], [3.8, 14.9, 8.0]]
  - [[6.6, 10.9, 7.0], [-19.8, 14.4, 3.0], [4.9, 13.2, 3.0]]
