neurodmc_add_test(neurodmc_plant_test
  SOURCES transfer_function_plant_test.cc williams_otto_test.cc williams_otto_plant_test.cc
          signal_pattern_test.cc
  LIBS neurodmc_plant neurodmc_test_support)
add_subdirectory(app)
