# The monitor: records every sample of a loop (or of all loops) to SQLite, joins the topics
# by sequence number for the ISE per cycle, shows a live view, and exports CSV, PNG plots and
# a summary. Everything but the shell is in a library, so the tests drive it without a
# process (and, except monitor_subscriber, without DDS): the run's set-up from the scenario,
# the main loop with its stop rule and view, and the report of the export too.
find_package(SQLite3 REQUIRED)

add_library(neurodmc_monitor
  vector_text.cc
  sqlite_db.cc
  log_meta.cc
  log_runs.cc
  log_added_columns.cc
  sample_log.cc
  log_reader.cc
  loop_view.cc
  monitor.cc
  monitor_subscriber.cc
  dmc_alone_reference.cc
  log_export.cc
  terminal_view.cc
  live_setup.cc
  stop_rule.cc
  console_view.cc
  monitor_loop.cc
  export_report.cc
)
neurodmc_expose_headers(neurodmc_monitor FOLDER tools/monitor)
target_link_libraries(neurodmc_monitor
  PUBLIC neurodmc_idl neurodmc_metrics neurodmc_process neurodmc_plant_config
         nlohmann_json::nlohmann_json
  PRIVATE SQLite::SQLite3 spdlog::spdlog)

# The command line, apart from the main that runs it.
add_library(neurodmc_monitor_options app/monitor_options.cc)
neurodmc_expose_headers(neurodmc_monitor_options FOLDER tools/monitor/app
  HEADERS monitor_options.h)
target_link_libraries(neurodmc_monitor_options PUBLIC neurodmc_process neurodmc_transport)

add_executable(neurodmc-monitor app/monitor_main.cc)
target_link_libraries(neurodmc-monitor PRIVATE neurodmc_monitor neurodmc_monitor_options
                      neurodmc_transport neurodmc_plant_config)
