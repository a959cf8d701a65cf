# The original Wood & Berry (1973) column: G22 = -19.4, disturbance dead times 8.1 and
# 3.4 min (the paper's Eq. 14 prints -19.8, 8 and 3; see NOTES.md).
name: wood-berry-1973
type: transfer_function_matrix
time_unit: min
sample_time: 3.0
outputs:
  - {name: x_D, unit: mol%, steady_state: 96.25}
  - {name: x_B, unit: mol%, steady_state: 0.5}
inputs:
  - {name: reflux, unit: lb/min, steady_state: 1.95}
  - {name: steam, unit: lb/min, steady_state: 1.71}
disturbances:
  - {name: feed, unit: lb/min, steady_state: 2.45}
transfer_functions:
  - [[12.8, 16.7, 1.0], [-18.9, 21.0, 3.0], [3.8, 14.9, 8.1]]
  - [[6.6, 10.9, 7.0], [-19.4, 14.4, 3.0], [4.9, 13.2, 3.4]]
