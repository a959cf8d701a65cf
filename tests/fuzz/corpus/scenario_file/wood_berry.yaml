# Lee & Park (1992) on the Wood-Berry column: the defaults of every wb-* experiment.
# Paths are relative to this file. Times are in the plant's unit (min).
plant: ../../plant/models/wood_berry_paper.yaml

# The DMC's model: the paper's transfer functions, sampled every 3 min. 200 coefficients
# (600 min) leave a truncation residual below 1e-10, so truncation changes nothing visible.
model:
  source: transfer_functions
  file: ../../plant/models/wood_berry_paper.yaml
  horizon: 200

dmc:                       # the paper's tuning
  prediction_horizon: 40   # P
  control_horizon: 5       # N
  output_weights: [1, 1]   # Γ = I
  move_suppression: [1, 1] # Λ = I

# The 4-10-2 network of Fig. 3 on D(k-n), n = 0..3: the paper's BPP, kept for the
# reproduction (without `delays` the model would choose 0..20). Everything else is the
# default (learner/LEARNING.md): the filtered update, its learning rate, and the scales from
# the model (2 x the steady-state feedforward over the disturbance range below, ±0.5 lb/min).
learner:
  delays: [0, 1, 2, 3]

experiments:
  training:                     # Fig. 4a: 900 min, 10 random steps of the feed rate
    cycle_duration: 900
    steps: 10
    disturbance_amplitude: [0.5]   # lb/min, levels drawn from ±0.5 (20 % of the feed)
    seed: 11
    cycles: 30
  generalization:               # Fig. 4b: a pattern like training's from another seed
    seed: 12
  fault:                        # Fig. 8c: half of the weights set to zero
    fraction: 0.5
    seeds: [1, 2, 3, 4, 5, 6, 7, 8]
  mismatch:                     # Figs. 8d-f: the plant is Eq. 15, the model stays Eq. 14
    plant: ../../plant/models/wood_berry_mismatch.yaml
  random:                       # Fig. 9: random set points and feed together, 320-min cycles
    cycle_duration: 320         # 107 samples of 3 min (321 min)
    steps: 4
    disturbance_amplitude: [0.5]
    setpoint_amplitude: [0.2, 0.2]
    seed: 21
    cycles: 30
