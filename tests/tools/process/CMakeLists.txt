neurodmc_add_test(neurodmc_child_process_test
  SOURCES child_process_test.cc
  LIBS neurodmc_process)
