neurodmc_add_test(neurodmc_monitor_test
  SOURCES vector_text_test.cc sample_log_test.cc loop_view_test.cc monitor_test.cc
          log_export_test.cc terminal_view_test.cc monitor_dds_test.cc monitor_cli_test.cc
  LIBS neurodmc_monitor)
# The CLI tests start the real binary.
add_dependencies(neurodmc_monitor_test neurodmc-monitor)
