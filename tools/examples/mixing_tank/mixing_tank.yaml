# neurodmc-controller's scenario for the mixing tank of this example:
#   neurodmc-controller --config tools/examples/mixing_tank/mixing_tank.yaml
# Paths are relative to this file. The operating point (the wire carries absolute values)
# is the plant file's steady state: 1 m, 50 °C; 50 + 50 L/min; 20 °C cold supply.
plant: mixing_tank_plant.yaml

# The DMC's model: the linearised transfer functions, sampled every 0.5 min. 200
# coefficients (100 min = 10 level time constants) leave a truncation residual of e^-10.
model:
  source: transfer_functions
  file: mixing_tank_plant.yaml
  horizon: 200

dmc:
  prediction_horizon: 30          # P: 15 min, three temperature time constants
  control_horizon: 5              # N
  output_weights: [20, 1]         # 5 cm of level cost as much as 1 °C
  move_suppression: [0.1, 0.1]    # per (L/min)²

# The network learns the feedforward of the cold-supply temperature (Eqs. 12-13). The
# linear answer to a step of ΔT_c is ΔF_h = −ΔF_c ≈ −0.83 ΔT_c, about ±4 L/min here.
learner:
  hidden_layers: [10]
  bias: false
  initial_weight_scale: 0.01
  seed: 1
  learning_rate: 0.05
  output_scale: [10.0, 10.0]      # L/min per unit of tanh output
  delays: [0, 1, 2, 3]
  disturbance_scale: [5.0]        # °C: the inputs are ΔT_c / 5, within ±1
