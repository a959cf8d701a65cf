# The Williams & Otto (1960) CSTR of Lee & Park (1992), Eqs. 19-27, with the typos of
# NOTES.md fixed. MVs F_a and T_r, disturbance F_b, CVs x_c and x_g (deviations from the
# steady state at the operating point, which the plant computes). Sampled every 1 min.
name: williams-otto
type: williams_otto
time_unit: min
sample_time: 1.0
outputs:
  - {name: x_c, unit: mass fraction}
  - {name: x_g, unit: mass fraction}
inputs:
  - {name: F_a, unit: kg/s, steady_state: 3.4}
  - {name: T_r, unit: degR, steady_state: 621.0}
disturbances:
  - {name: F_b, unit: kg/s, steady_state: 9.76}
parameters:
  density: 800.9      # kg/m3
  volume: 2.63        # m3
solver:
  relative_tolerance: 1.0e-8
  absolute_tolerance: 1.0e-12
