# The Wood-Berry column of wood_berry.yaml with bad CV readings handled the industrial way
# (controller/BAD_VALUES.md): a bad x_B (NaN, or outside its valid range) is predicted from the
# model for 3 samples, then dropped from the DMC, and comes back through a 5-sample ramp of
# its set point; x_D is critical: 2 predicted samples, then the controller holds the MVs.
# Try it: neurodmc-launch tools/scenarios/wood_berry_bad_values.yaml --lockstep --cycles 1
#           --bad-reading x_B:100:130
plant: ../../plant/models/wood_berry_paper.yaml

model:
  source: transfer_functions
  file: ../../plant/models/wood_berry_paper.yaml
  horizon: 200

dmc:
  prediction_horizon: 40
  control_horizon: 5
  output_weights: [1, 1]
  move_suppression: [1, 1]

bad_values:
  outputs:
    budget: [2, 3]
    critical: [true, false]
    # The instruments' spans (mol%). The linear model's x_B goes below 0 under the feed's
    # steps (its gain is 4.9 mol% per lb/min around 0.5 mol%), so its span here is wide.
    valid: [[80, 100], [-10, 10]]
  return_samples: 5

learner:
  delays: [0, 1, 2, 3]

experiments:
  training:
    cycle_duration: 900
    steps: 10
    disturbance_amplitude: [0.5]
    seed: 11
    cycles: 30
  generalization:
    seed: 12
