neurodmc_add_test(neurodmc_cycle_accumulator_test
  SOURCES cycle_accumulator_test.cc
  LIBS neurodmc_experiment)
