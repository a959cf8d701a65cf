# Lee & Park (1992) on the Williams-Otto reactor at the paper's disturbance range: F_b
# within ±5 kg/s. At −5 kg/s the F_a that would hold x_c and x_g is below zero, which no
# feed can be: the limits keep F_a ≥ 0 (and its valve moves at most 1 kg/s per minute), so
# the DMC's moves solve the constrained problem (controller/LIMITS.md) and the run goes on
# with the CVs off their set points while F_a is at 0. The rest is williams_otto.yaml's.
plant: ../../plant/models/williams_otto.yaml

model:
  source: step_test
  step: [1.0, 1.0, 1.0]
  horizon: 60

dmc:
  prediction_horizon: 20
  control_horizon: 5
  output_weights: [1, 1]
  move_suppression: [0.001, 0.001]

limits:
  inputs:                       # F_a in kg/s, T_r in °R (absolute)
    min: [0.0, none]
    rate: [1.0, none]

# The same 4-10-2 network as for Wood-Berry (the paper's BPP); the rest is the default.
learner:
  delays: [0, 1, 2, 3]

experiments:
  training:                     # 500 min, 10 random steps of F_b within ±5 kg/s
    cycle_duration: 500
    steps: 10
    disturbance_amplitude: [5.0]
    seed: 31
    cycles: 40
  generalization:
    seed: 32
  fault:
    fraction: 0.5
    seeds: [1, 2, 3, 4]
