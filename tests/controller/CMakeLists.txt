neurodmc_add_test(neurodmc_controller_test
  SOURCES step_response_model_test.cc dmc_test.cc neural_dmc_test.cc rejection_test.cc
          controller_node_test.cc clocked_inputs_test.cc
  LIBS neurodmc_controller neurodmc_test_support)
add_subdirectory(app)
