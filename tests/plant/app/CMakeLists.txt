# The plant side's runner, hold and sources: no DDS, no real time (fake ports and clock).
neurodmc_add_test(neurodmc_plant_app_test
  SOURCES control_hold_test.cc control_mailbox_test.cc plant_runner_test.cc
          simulated_plant_source_test.cc plant_setup_test.cc
  LIBS neurodmc_plant_app neurodmc_test_support)

# The Fast DDS ports against a fake controller in this process (no other process).
neurodmc_add_test(neurodmc_plant_dds_test
  SOURCES fast_dds_plant_ports_test.cc
  LIBS neurodmc_plant_dds)
