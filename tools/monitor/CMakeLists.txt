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
  log_replay.cc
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

# The operator's web page (--http): Debian's cpp-httplib serves it, and Debian's libjs-dygraphs
# (read from where the package installed it, at run time) draws its charts. The page's own
# files (hmi/web/) are compiled in, so a monitor serves the page it was built with.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)
find_path(NEURODMC_DYGRAPHS_DIR dygraph.min.js PATHS /usr/share/javascript/dygraphs
          NO_DEFAULT_PATH)
if(NOT NEURODMC_DYGRAPHS_DIR)
  message(WARNING "libjs-dygraphs is not installed: the monitor's web page will have no charts")
  set(NEURODMC_DYGRAPHS_DIR "/usr/share/javascript/dygraphs")
endif()
set(hmi_web_files index.html loop.html hmi.js hmi.css)
set(NEURODMC_HMI_ASSET_ENTRIES "")
foreach(name IN LISTS hmi_web_files)
  file(READ ${CMAKE_CURRENT_SOURCE_DIR}/hmi/web/${name} body)
  if(body MATCHES "\\)NEURODMC_WEB\"")
    message(FATAL_ERROR "hmi/web/${name} holds the raw string's end marker")
  endif()
  get_filename_component(extension ${name} LAST_EXT)
  set(type "text/html; charset=utf-8")
  if(extension STREQUAL ".js")
    set(type "application/javascript; charset=utf-8")
  elseif(extension STREQUAL ".css")
    set(type "text/css; charset=utf-8")
  endif()
  string(APPEND NEURODMC_HMI_ASSET_ENTRIES
         "    {\"${name}\", {R\"NEURODMC_WEB(${body})NEURODMC_WEB\", \"${type}\"}},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS hmi/web/${name})
endforeach()
list(LENGTH hmi_web_files NEURODMC_HMI_ASSET_COUNT)
configure_file(hmi/hmi_assets.cc.in ${CMAKE_CURRENT_BINARY_DIR}/hmi_assets.cc @ONLY)

add_library(neurodmc_monitor_hmi
  hmi/live_feed.cc
  hmi/hmi_json.cc
  hmi/operator_action.cc
  hmi/http_address.cc
  hmi/hmi_server.cc
  ${CMAKE_CURRENT_BINARY_DIR}/hmi_assets.cc
)
neurodmc_expose_headers(neurodmc_monitor_hmi FOLDER tools/monitor/hmi)
target_link_libraries(neurodmc_monitor_hmi
  PUBLIC neurodmc_monitor
  PRIVATE PkgConfig::CPP_HTTPLIB spdlog::spdlog)

# The shell's parts for --http: the page's start and its DDS writers.
add_library(neurodmc_monitor_web app/web_page.cc app/dds_operator_port.cc)
neurodmc_expose_headers(neurodmc_monitor_web FOLDER tools/monitor/app
  HEADERS web_page.h dds_operator_port.h)
target_link_libraries(neurodmc_monitor_web
  PUBLIC neurodmc_monitor_hmi neurodmc_monitor_options neurodmc_idl
  PRIVATE neurodmc_keystore neurodmc_config spdlog::spdlog)
target_compile_definitions(neurodmc_monitor_web PRIVATE
  NEURODMC_DYGRAPHS_DIR="${NEURODMC_DYGRAPHS_DIR}")
target_link_libraries(neurodmc-monitor PRIVATE neurodmc_monitor_web)
