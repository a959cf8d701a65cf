neurodmc_add_test(neurodmc_modeling_test
  SOURCES plant_step_response_test.cc
  LIBS neurodmc_modeling)
