neurodmc_add_test(neurodmc_metrics_test
  SOURCES cycle_accumulator_test.cc axis_label_test.cc
  LIBS neurodmc_metrics)
