# The plant side of a loop. The runner (the loop of every plant-side process: set points,
# the handshake, pacing, late controls, ISE) and the control hold are transport-free; the
# simulated source reads the scenario; the Fast DDS ports are the one part that talks DDS.
add_library(neurodmc_plant_runner control_hold.cc control_mailbox.cc plant_runner.cc run_clock.cc)
target_include_directories(neurodmc_plant_runner PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(neurodmc_plant_runner PUBLIC neurodmc_plant neurodmc_experiment
                      neurodmc_process spdlog::spdlog)

add_library(neurodmc_plant_app run_schedule.cc plant_run_options.cc plant_setup.cc
            simulated_plant_source.cc)
target_include_directories(neurodmc_plant_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(neurodmc_plant_app PUBLIC neurodmc_plant_runner neurodmc_config
                      neurodmc_process)

add_library(neurodmc_plant_dds sample_writers.cc fast_dds_plant_ports.cc)
target_include_directories(neurodmc_plant_dds PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(neurodmc_plant_dds PUBLIC neurodmc_plant_runner neurodmc_idl)

add_executable(neurodmc-plant plant_main.cc)
target_link_libraries(neurodmc-plant PRIVATE neurodmc_plant_app neurodmc_plant_dds
                      neurodmc_transport nlohmann_json::nlohmann_json)
