neurodmc_add_test(neurodmc_controller_test
  SOURCES step_response_model_test.cc dmc_test.cc neural_dmc_test.cc rejection_test.cc
          controller_node_test.cc clocked_inputs_test.cc readback_test.cc node_memory_test.cc
          constrained_dmc_test.cc control_guard_test.cc network_effect_test.cc
          dropped_output_gains_test.cc cv_health_test.cc bad_values_test.cc
          hold_aware_gain_test.cc
  LIBS neurodmc_controller neurodmc_modeling neurodmc_test_support)
# The step-test core (controller/step_test_plan, step_response_identification) against
# analytic truths; the simulation of a test runs an in-process plant.
neurodmc_add_test(neurodmc_step_test_core_test
  SOURCES step_test_plan_test.cc step_response_identification_test.cc
  LIBS neurodmc_controller neurodmc_modeling neurodmc_plant)
neurodmc_add_test(neurodmc_dense_qp_solver_test
  SOURCES dense_qp_solver_test.cc
  LIBS neurodmc_controller neurodmc_test_support)
add_subdirectory(app)
