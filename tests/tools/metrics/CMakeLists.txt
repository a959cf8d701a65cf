neurodmc_add_test(neurodmc_metrics_test
  SOURCES cycle_accumulator_test.cc
  LIBS neurodmc_metrics)
