# The plant process: a thin shell around a simulator and the run's schedule.
add_library(neurodmc_plant_app run_schedule.cc plant_run_options.cc)
target_include_directories(neurodmc_plant_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(neurodmc_plant_app PUBLIC neurodmc_config neurodmc_process)

add_executable(neurodmc-plant plant_main.cc)
target_link_libraries(neurodmc-plant PRIVATE neurodmc_plant_app neurodmc_idl neurodmc_transport
                      neurodmc_experiment nlohmann_json::nlohmann_json)
