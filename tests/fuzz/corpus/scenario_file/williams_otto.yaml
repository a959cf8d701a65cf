# Lee & Park (1992) on the Williams-Otto reactor: the defaults of the wo experiment.
# Paths are relative to this file. Times in minutes; the ODEs run in seconds inside.
plant: ../../plant/models/williams_otto.yaml

# Step-response coefficients by perturbing the nonlinear model with a unit step at the
# steady state (1 kg/s of F_a, 1 °R of T_r, 1 kg/s of F_b), as the paper did.
model:
  source: step_test
  step: [1.0, 1.0, 1.0]
  horizon: 60

dmc:                            # the paper's tuning
  prediction_horizon: 20        # P
  control_horizon: 5            # N
  output_weights: [1, 1]        # Γ = I
  move_suppression: [0.001, 0.001]  # Λ = 0.001 I

# The same 4-10-2 network as for Wood-Berry (the paper's BPP); the rest is the default.
learner:
  delays: [0, 1, 2, 3]

experiments:
  # The paper draws F_b within ±5 kg/s. At −5 kg/s the F_a that holds x_c and x_g would
  # have to fall below zero, which the plant refuses (a feed cannot be negative), so the
  # default draws within ±3 kg/s.
  training:                     # 500 min, 10 random steps of F_b
    cycle_duration: 500
    steps: 10
    disturbance_amplitude: [3.0]
    seed: 31
    cycles: 40
  generalization:
    seed: 32
  fault:
    fraction: 0.5
    seeds: [1, 2, 3, 4]
