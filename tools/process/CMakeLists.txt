# What every process shell shares: common options, logging, signals, exit codes.
add_library(neurodmc_process process_support.cc child_process.cc)
target_include_directories(neurodmc_process PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(neurodmc_process PUBLIC CLI11::CLI11 spdlog::spdlog neurodmc_config)

# --qos, --udp, --discovery-server → Participant options (the shells that talk DDS).
add_library(neurodmc_transport transport_options.cc)
target_link_libraries(neurodmc_transport PUBLIC neurodmc_process neurodmc_idl)
