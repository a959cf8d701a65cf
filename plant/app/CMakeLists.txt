# The plant process: a thin shell around a simulator and the run's schedule.
add_library(neurodmc_plant_app run_schedule.cc plant_run_options.cc)
# It links neither the controller nor the learner: the plant reads only its part of a scenario.
neurodmc_expose_headers(neurodmc_plant_app FOLDER plant/app)
target_link_libraries(neurodmc_plant_app PUBLIC neurodmc_plant_config neurodmc_process)

add_executable(neurodmc-plant plant_main.cc)
target_link_libraries(neurodmc-plant PRIVATE neurodmc_plant_app neurodmc_idl neurodmc_transport
                      neurodmc_metrics nlohmann_json::nlohmann_json)
