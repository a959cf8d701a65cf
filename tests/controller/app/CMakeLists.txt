# The application's logic, tested without DDS (this binary does not link the wire types).
neurodmc_add_test(neurodmc_controller_app_test
  SOURCES clocked_mailbox_test.cc loop_instance_test.cc controller_application_test.cc
          loop_spec_test.cc loop_builder_test.cc controller_checkpoint_test.cc silence_watch_test.cc
          takeover_watch_test.cc
  LIBS neurodmc_controller_app neurodmc_test_support)
# The DDS adapter, and the whole per-sample path down to the wire messages.
neurodmc_add_test(neurodmc_controller_dds_test
  SOURCES control_adapter_test.cc dds_controller_port_test.cc per_sample_path_test.cc
  LIBS neurodmc_controller_dds neurodmc_test_support)
