# neurodmc-relay: a faulty network between a plant and its controller. The fault schedule
# and the faulty path are a library without DDS, tested on their own; the shell joins two
# domains with the typed readers and writers.
add_library(neurodmc_relay fault_spec.cc fault_schedule.cc)
neurodmc_expose_headers(neurodmc_relay FOLDER tools/relay)
target_link_libraries(neurodmc_relay PUBLIC neurodmc_common)

add_library(neurodmc_relay_app app/relay.cc)
neurodmc_expose_headers(neurodmc_relay_app FOLDER tools/relay/app)
target_link_libraries(neurodmc_relay_app PUBLIC neurodmc_relay neurodmc_transport
                      nlohmann_json::nlohmann_json)

add_executable(neurodmc-relay app/relay_main.cc)
target_link_libraries(neurodmc-relay PRIVATE neurodmc_relay_app neurodmc_metrics)
