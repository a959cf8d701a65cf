# neurodmc-relay: the fault schedule and the faulty path (no DDS); the relay between real
# processes is tests/integration/lossy_network_test.cc.
neurodmc_add_test(neurodmc_relay_test
  SOURCES fault_schedule_test.cc faulty_path_test.cc
  LIBS neurodmc_relay)
