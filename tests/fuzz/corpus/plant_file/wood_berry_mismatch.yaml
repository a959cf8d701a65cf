# The mismatched "real process" of Lee & Park (1992), Eq. 15: gains off by 30 %, time
# constants by 60-100 %, dead times by 30-100 % against Eq. 14; the disturbance part is
# exact.
name: wood-berry-mismatch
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
  - [[9.0, 26.7, 2.0], [-14.9, 41.0, 5.0], [3.8, 14.9, 8.0]]
  - [[4.6, 20.9, 5.0], [-14.4, 24.4, 4.0], [4.9, 13.2, 3.0]]
