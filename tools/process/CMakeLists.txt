# What every process shell shares: common options, logging, signals, exit codes.
add_library(neurodmc_process process_support.cc child_process.cc real_time.cc)
neurodmc_expose_headers(neurodmc_process FOLDER tools/process
  HEADERS process_support.h child_process.h cli_app_fwd.h real_time.h)
target_link_libraries(neurodmc_process PUBLIC CLI11::CLI11 spdlog::spdlog neurodmc_common)

# --qos, --udp, --discovery-server → Participant options (the shells that talk DDS).
add_library(neurodmc_transport transport_options.cc)
neurodmc_expose_headers(neurodmc_transport FOLDER tools/process HEADERS transport_options.h)
target_link_libraries(neurodmc_transport PUBLIC neurodmc_process neurodmc_idl PRIVATE neurodmc_keystore)
