neurodmc_add_test(neurodmc_monitor_test
  SOURCES vector_text_test.cc sample_log_test.cc loop_view_test.cc monitor_test.cc
          log_export_test.cc terminal_view_test.cc monitor_dds_test.cc live_setup_test.cc
          stop_rule_test.cc console_view_test.cc monitor_loop_test.cc export_report_test.cc
  LIBS neurodmc_monitor)

# The CLI tests start the real binary: run them one at a time, with the other process tests.
neurodmc_add_test(neurodmc_monitor_cli_test
  SOURCES monitor_cli_test.cc
  LIBS neurodmc_monitor neurodmc_keystore PkgConfig::CPP_HTTPLIB
  LABEL integration)
add_dependencies(neurodmc_monitor_cli_test neurodmc-monitor)

# The web page's server (tools/monitor/hmi) through a real HTTP client on loopback; the page
# itself in a browser is tests/hmi.
neurodmc_add_test(neurodmc_monitor_hmi_test
  SOURCES hmi_test.cc
  LIBS neurodmc_monitor_hmi PkgConfig::CPP_HTTPLIB)
