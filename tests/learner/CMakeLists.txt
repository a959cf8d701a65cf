neurodmc_add_test(neurodmc_learner_test
  SOURCES mlp_test.cc bpp_test.cc disturbance_error_learner_test.cc weight_file_test.cc
          fault_injection_test.cc filtered_update_test.cc feedforward_scales_test.cc
  LIBS neurodmc_learner neurodmc_test_support)
neurodmc_add_test(neurodmc_learning_supervisor_test
  SOURCES learning_supervisor_test.cc
  LIBS neurodmc_learner neurodmc_test_support)
neurodmc_add_test(neurodmc_learning_watch_test
  SOURCES learning_watch_test.cc
  LIBS neurodmc_learner neurodmc_test_support)
