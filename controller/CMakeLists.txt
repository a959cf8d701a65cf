# Step-response models, DMC, the split of ΔU_c, feedforward DMC, step-test identification.
# May use the learner; knows no plant (tools/modeling joins the two) and no transport.
add_library(neurodmc_controller
  step_response_model.cc
  dmc.cc
  neural_dmc.cc
  move_limits.cc
  constrained_moves.cc
  gain_problem.cc
  dropped_output_gains.cc
  cv_health.cc
  rejection.cc
  controller_node.cc
  clocked_inputs.cc
  step_test_plan.cc
  step_response_identification.cc
  dense_qp_solver.cc
  network_effect.cc
  hold_aware_gain.cc
)
neurodmc_expose_headers(neurodmc_controller FOLDER controller)
target_link_libraries(neurodmc_controller PUBLIC Eigen3::Eigen neurodmc_learner neurodmc_common)
add_subdirectory(app)
